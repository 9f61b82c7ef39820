"""The one lambdify: names that would break the generated code, numbers NumPy cannot take."""

import numpy as np
import sympy as sp

from swept.lambdified import lambdify, vectorise

x = sp.Symbol("x", real=True)


def test_arguments_named_like_numpy_or_python_internals():
    for name in ("arctan2", "sin", "numpy", "__debug__", "_", "lambda"):
        q = sp.Symbol(name, real=True)
        fn = lambdify([q], sp.atan2(q, 1) + q**2)
        assert np.isclose(fn(1.0), np.pi / 4 + 1), name


def test_complex_infinity_is_nan_and_huge_exact_numbers_are_floats():
    huge = sp.Integer(10) ** 400 * sp.asin(sp.Rational(1, 10**200)) ** 2  # = 1, exactly near
    fn = lambdify([x], [sp.atan2(huge * x, 1), sp.zoo * x])
    first, second = fn(1.0)
    assert np.isclose(first, np.pi / 4) and np.isnan(second)
    big = sp.Integer(10) ** 5000  # past the 4300-digit printing limit
    assert np.isclose(lambdify([x], sp.atan2(big * x, big))(1.0), np.pi / 4)


def test_complex_values_are_nan_where_not_real():
    with np.errstate(invalid="ignore"):
        values = vectorise([sp.sqrt(x - 1), x], (x,))(np.array([[0.0], [5.0]]))
    assert np.isnan(values[0, 0]) and np.isclose(values[1, 0], 2.0) and values[1, 1] == 5
    root = vectorise([sp.I * x + 1], (x,))(np.array([[0.0], [1.0]]))
    assert root[0, 0] == 1.0 and np.isnan(root[1, 0])


def test_constants_inside_functions_of_the_parameters_are_floats():
    """Each largest constant part is evaluated alone, whatever it holds: a root of a
    quintic (CRootOf, whose Poly holds a symbol of its own), a near-zero difference of
    exact numbers, a huge power of a parameter; the parameters' own terms are untouched."""
    from swept.lambdified import _floats

    t = sp.Symbol("t")
    quintic = sp.CRootOf(t**5 - t - 1, 0)
    tiny = sp.cos(sp.pi / 18) ** 2 + sp.sin(sp.pi / 18) ** 2 - 1  # exactly 0, not simplified
    expr = quintic * x + tiny * x**2 + sp.cos(17 * sp.pi / 18) + x ** (10**30)
    floats = _floats(expr)
    assert not floats.atoms(sp.CRootOf) and floats.free_symbols == {x}
    value = lambdify([x], expr)(0.5)
    assert np.isclose(value, 1.1673039782614187 * 0.5 + np.cos(17 * np.pi / 18))
    assert np.isclose(float(_floats(quintic)), 1.1673039782614187, rtol=1e-15, atol=0)
