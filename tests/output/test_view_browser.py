"""Open view.html in headless Chromium and check that WebGL draws every stratum, offline
(plotly.js loaded from the plotly.min.js written beside the page).

The browser is driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``:
JSON messages ending in NUL on fds 3 and 4), so only the standard library is needed.
"""

from __future__ import annotations

import base64
import fcntl
import io
import json
import os
import queue
import subprocess
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from swept.output.colours import KIND_COLOURS, hex_to_rgb
from swept.output.viewer import PLOTLY_SCRIPT, write_view_html

CHROMIUM = Path("/usr/bin/chromium")
WIDTH, HEIGHT = 1000, 800
# Headless Chromium in a container: no GPU and no sandbox; WebGL through SwiftShader.
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    f"--window-size={WIDTH},{HEIGHT}",
    "--remote-debugging-pipe",
]
TIMEOUT = 20.0
# Resolves once plotly's WebGL canvas exists and two more frames have been drawn.
RENDERED = """new Promise(done => {
  const poll = () => document.querySelector('.gl-container canvas')
    ? requestAnimationFrame(() => requestAnimationFrame(() => done(true)))
    : setTimeout(poll, 50);
  poll();
})"""
WEBGL = """(() => {
  const canvas = document.querySelector('.gl-container canvas');
  return !!canvas && !!(canvas.getContext('webgl2') || canvas.getContext('webgl'));
})()"""

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(), reason=f"needs a headless Chromium at {CHROMIUM}"),
]


def _above_four(fd: int) -> int:
    """``fd`` moved to the lowest free descriptor from 5 up (close-on-exec, as before)."""
    moved = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 5)
    os.close(fd)
    return moved


class DevTools:
    """A minimal DevTools-protocol client for a Chromium started with a debugging pipe."""

    def __init__(self, user_data_dir: Path) -> None:
        to_browser, self._to_browser = os.pipe()
        self._from_browser, from_browser = os.pipe()
        # Chromium reads fd 3 and writes fd 4. Moved to fds >= 5 first, the pipe ends cannot
        # be overwritten by the dup2 calls that put them there in the child.
        to_browser, from_browser = (_above_four(fd) for fd in (to_browser, from_browser))

        def map_pipes() -> None:
            os.dup2(to_browser, 3)
            os.dup2(from_browser, 4)

        self.process = subprocess.Popen(
            [str(CHROMIUM), *FLAGS, f"--user-data-dir={user_data_dir}", "about:blank"],
            pass_fds=(3, 4),
            preexec_fn=map_pipes,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(to_browser)
        os.close(from_browser)
        self._messages: queue.Queue[dict[str, Any] | None] = queue.Queue()
        self._next_id = 0
        self.events: list[dict[str, Any]] = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        buffer = b""
        with os.fdopen(self._from_browser, "rb", buffering=0) as pipe:
            while chunk := pipe.read(1 << 16):
                *messages, buffer = (buffer + chunk).split(b"\0")
                for message in messages:
                    self._messages.put(json.loads(message))
        self._messages.put(None)

    def _receive(self) -> dict[str, Any]:
        message = self._messages.get(timeout=TIMEOUT)
        if message is None:
            raise RuntimeError("Chromium closed the DevTools pipe")
        return message

    def send(self, method: str, session: str | None = None, **params: Any) -> dict[str, Any]:
        """Send one command and wait for its answer, keeping the events that come first."""
        self._next_id += 1
        command = {"id": self._next_id, "method": method, "params": params}
        if session is not None:
            command["sessionId"] = session
        os.write(self._to_browser, json.dumps(command).encode() + b"\0")
        while (message := self._receive()).get("id") != self._next_id:
            self.events.append(message)
        if "error" in message:
            raise RuntimeError(f"{method}: {message['error']}")
        return message["result"]

    def wait_for(self, method: str) -> None:
        """Wait for the first event ``method`` (or find it among those already received)."""
        while not any(e.get("method") == method for e in self.events):
            self.events.append(self._receive())

    def close(self) -> None:
        try:
            self.send("Browser.close")
            self.process.wait(timeout=10)
        finally:
            if self.process.poll() is None:
                self.process.kill()
                self.process.wait()
            os.close(self._to_browser)

    def problems(self) -> list[str]:
        """JavaScript exceptions, console errors and error log entries, as text."""
        found = []
        for event in self.events:
            method, params = event.get("method"), event.get("params", {})
            if method == "Runtime.exceptionThrown":
                details = params["exceptionDetails"]
                found.append(details.get("exception", {}).get("description", details["text"]))
            elif method == "Runtime.consoleAPICalled" and params["type"] in ("error", "assert"):
                found.append(
                    " ".join(str(a.get("value", a.get("description"))) for a in params["args"])
                )
            elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
                found.append(params["entry"]["text"])
        return found

    def requested_urls(self) -> list[str]:
        return [
            e["params"]["request"]["url"]
            for e in self.events
            if e.get("method") == "Network.requestWillBeSent"
        ]


@dataclass
class Rendered:
    """What the browser saw: the screenshot, WebGL, plotly's trace count, problems, URLs."""

    png: bytes
    webgl: bool
    traces: int
    problems: list[str]
    urls: list[str]

    @property
    def image(self) -> np.ndarray:
        from PIL import Image

        return np.asarray(Image.open(io.BytesIO(self.png)).convert("RGB"))


def render(html: Path, user_data_dir: Path) -> Rendered:
    """Load ``html`` in a fresh headless Chromium and screenshot it once WebGL has drawn."""
    browser = DevTools(user_data_dir)
    try:
        targets = browser.send("Target.getTargets")["targetInfos"]
        page = next(t["targetId"] for t in targets if t["type"] == "page")
        session = browser.send("Target.attachToTarget", targetId=page, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.send(f"{domain}.enable", session)
        browser.send(
            "Emulation.setDeviceMetricsOverride",
            session,
            width=WIDTH,
            height=HEIGHT,
            deviceScaleFactor=1,
            mobile=False,
        )
        browser.send("Page.navigate", session, url=html.as_uri())
        browser.wait_for("Page.loadEventFired")
        browser.send("Runtime.evaluate", session, expression=RENDERED, awaitPromise=True)

        def value(expression: str) -> Any:
            answer = browser.send(
                "Runtime.evaluate", session, expression=expression, returnByValue=True
            )
            return answer["result"]["value"]

        webgl = value(WEBGL)
        traces = value("document.querySelector('.js-plotly-plot').data.length")
        png = base64.b64decode(
            browser.send("Page.captureScreenshot", session, format="png")["data"]
        )
    finally:
        browser.close()
    return Rendered(png, webgl, traces, browser.problems(), browser.requested_urls())


def kind_pixels(region: np.ndarray, colour: str) -> int:
    """Pixels whose chromaticity is that of ``colour`` (any shading), excluding greys."""
    rgb = region.reshape(-1, 3).astype(float)
    total = rgb.sum(axis=1, keepdims=True)
    saturated = (rgb.max(axis=1) - rgb.min(axis=1)) > 40
    base = hex_to_rgb(colour)
    close = np.abs(rgb / np.maximum(total, 1) - base / base.sum()).max(axis=1) < 0.04
    return int((saturated & close).sum())


def test_view_renders_in_chromium(tmp_path: Path, strata, patches) -> None:
    html = write_view_html(tmp_path / "view.html", strata, patches, "browser test")
    seen = render(html, tmp_path / "profile")
    (tmp_path / "screenshot.png").write_bytes(seen.png)  # left for a look when this fails

    assert seen.problems == []
    assert seen.webgl, "no WebGL context on plotly's canvas"
    assert seen.traces == len(strata)
    offline = ("file:", "data:", "blob:")
    assert [u for u in seen.urls if not u.startswith(offline)] == [], "the view went online"
    assert html.with_name(PLOTLY_SCRIPT).as_uri() in seen.urls  # plotly.js from beside it
    image = seen.image
    assert image.shape == (HEIGHT, WIDTH, 3)
    # The 3-D scene: below the title, left of the legend.
    plot = image[int(0.08 * HEIGHT) :, : int(0.8 * WIDTH)]
    assert plot.std() > 30, "the plot area is (almost) blank"
    for kind, colour in KIND_COLOURS.items():
        assert kind_pixels(plot, colour) > 2000, f"no {kind} surface drawn"
