"""Load a page in headless Chromium and report what a reader would see go wrong.

Chromium is driven through the DevTools protocol over a pipe (``--remote-debugging-pipe``:
JSON messages separated by NUL bytes on file descriptors 3 and 4), so no browser driver
package is needed. :func:`inspect_page` returns the console errors, failed loads, and the
state of every image, video and legend on the page. Tests skip where Debian's chromium is
not installed (``CHROMIUM is None``).
"""

from __future__ import annotations

import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

CHROMIUM = next((p for p in ("/usr/bin/chromium", "/usr/bin/chromium-browser")
                 if shutil.which(p)), None)  # fmt: skip
SKIP_REASON = ("Debian's chromium is not installed here (/usr/bin/chromium; "
               "apt-get install chromium); the pages need a real browser")  # fmt: skip
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--mute-audio", "--remote-debugging-pipe")  # fmt: skip

# Run in the page once it has loaded: waits for every video's metadata (or error), then
# describes images, videos, legends and links.
PROBE = """
(async () => {
  const videos = [...document.querySelectorAll('video')];
  await Promise.all(videos.map(v => v.readyState >= 1 || v.error ? null : new Promise(ok => {
    v.addEventListener('loadedmetadata', ok); v.addEventListener('error', ok);
    setTimeout(ok, 10000); })));
  return {
    title: document.title,
    images: [...document.images].map(i => ({alt: i.alt, src: i.currentSrc.slice(0, 64),
      complete: i.complete, width: i.naturalWidth, height: i.naturalHeight})),
    videos: videos.map(v => ({src: v.currentSrc, ready: v.readyState, duration: v.duration,
      width: v.videoWidth, height: v.videoHeight, error: v.error ? v.error.code : null})),
    legends: [...document.querySelectorAll('.legend')].map(l => l.innerText),
    links: [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')),
    overflow: document.documentElement.scrollWidth - document.documentElement.clientWidth,
    cells: [...document.querySelectorAll('td')].slice(0, 200).map(c => {
      const style = getComputedStyle(c);
      return {cls: c.className, px: parseFloat(style.fontSize), wrap: style.whiteSpace};
    }),
  };
})()
"""


@dataclass
class PageReport:
    """What the browser saw: ``errors`` lists console errors, exceptions and failed loads."""

    errors: list[str] = field(default_factory=list)
    page: dict[str, Any] = field(default_factory=dict)
    result: Any = None  # what the ``script`` of :func:`inspect_page` returned


class _Pipe:
    def __init__(self, proc: subprocess.Popen[bytes], write_fd: int, read_fd: int) -> None:
        self.proc, self.write_fd, self.read_fd = proc, write_fd, read_fd
        self.buffer = b""
        self.next_id = 0
        self.events: list[dict[str, Any]] = []

    def send(self, method: str, params: dict[str, Any] | None = None,
             session: str | None = None) -> int:  # fmt: skip
        self.next_id += 1
        message: dict[str, Any] = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.write_fd, json.dumps(message).encode() + b"\0")
        return self.next_id

    def read(self, deadline: float) -> dict[str, Any]:
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.read_fd], [], [], left)[0]:
                raise TimeoutError("chromium did not answer in time")
            chunk = os.read(self.read_fd, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method: str, params: dict[str, Any] | None = None, session: str | None = None,
             timeout: float = 60.0) -> dict[str, Any]:  # fmt: skip
        wanted = self.send(method, params, session)
        deadline = time.monotonic() + timeout
        while True:
            message = self.read(deadline)
            if message.get("id") == wanted:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return dict(message.get("result", {}))
            self.events.append(message)

    def wait_for(self, method: str, timeout: float = 60.0) -> dict[str, Any]:
        deadline = time.monotonic() + timeout
        for i, message in enumerate(self.events):
            if message.get("method") == method:
                return self.events.pop(i)
        while True:
            message = self.read(deadline)
            if message.get("method") == method:
                return message
            self.events.append(message)


def _errors(events: list[dict[str, Any]]) -> list[str]:
    found = []
    for message in events:
        method, params = message.get("method"), message.get("params", {})
        if method == "Runtime.exceptionThrown":
            found.append(f"exception: {params['exceptionDetails'].get('text')}")
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            found.append(f"console.{params['type']}: {params.get('args')}")
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            found.append(f"log: {params['entry'].get('text')} {params['entry'].get('url', '')}")
        elif method == "Network.loadingFailed" and not params.get("canceled"):
            found.append(f"load failed: {params.get('errorText')} ({params.get('type')})")
    return found


def _high_pipe() -> tuple[int, int]:
    """A pipe whose two descriptors are both above 4."""
    held = []
    while True:
        r, w = os.pipe()
        if min(r, w) > 4:
            for fd in held:
                os.close(fd)
            return r, w
        held += [r, w]


def inspect_page(page: Path, timeout: float = 90.0, script: str | None = None) -> PageReport:
    """Open ``page`` (a local HTML file) in headless Chromium and describe what loaded;
    ``script``, a JavaScript expression (a promise is awaited), then runs in the page and
    its JSON value is :attr:`PageReport.result`."""
    assert CHROMIUM is not None, SKIP_REASON
    # keep our ends clear of 3 and 4, which the child's copies must occupy
    to_browser_r, to_browser_w = _high_pipe()
    from_browser_r, from_browser_w = _high_pipe()
    with tempfile.TemporaryDirectory() as profile:

        def child_fds() -> None:  # the protocol's fixed descriptors: 3 in, 4 out
            os.dup2(to_browser_r, 3)
            os.dup2(from_browser_w, 4)

        proc = subprocess.Popen([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "about:blank"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                preexec_fn=child_fds, pass_fds=(3, 4))
        os.close(to_browser_r)
        os.close(from_browser_w)
        pipe = _Pipe(proc, to_browser_w, from_browser_r)
        try:
            return _inspect(pipe, page.resolve().as_uri(), timeout, script)
        finally:
            try:
                pipe.send("Browser.close")
                proc.wait(timeout=15)
            except Exception:
                proc.kill()
                proc.wait()
            os.close(to_browser_w)
            os.close(from_browser_r)


def _evaluate(pipe: _Pipe, session: str, expression: str, timeout: float) -> Any:
    result = pipe.call("Runtime.evaluate", {"expression": expression, "awaitPromise": True,
                                            "returnByValue": True}, session=session,
                       timeout=timeout)  # fmt: skip
    if "exceptionDetails" in result:
        raise RuntimeError(f"script failed: {result['exceptionDetails']}")
    return result["result"].get("value")


def _inspect(pipe: _Pipe, url: str, timeout: float, script: str | None = None) -> PageReport:
    targets = pipe.call("Target.getTargets", timeout=timeout)["targetInfos"]
    page_id = next(t["targetId"] for t in targets if t["type"] == "page")
    session = pipe.call("Target.attachToTarget", {"targetId": page_id, "flatten": True})[
        "sessionId"]
    for domain in ("Page", "Runtime", "Log", "Network"):
        pipe.call(f"{domain}.enable", session=session)
    pipe.events.clear()
    pipe.call("Page.navigate", {"url": url}, session=session)
    pipe.wait_for("Page.loadEventFired", timeout)
    page = _evaluate(pipe, session, PROBE, timeout)
    result = _evaluate(pipe, session, script, timeout) if script else None
    time.sleep(0.2)  # late console messages
    try:
        while True:
            pipe.events.append(pipe.read(time.monotonic() + 0.3))
    except TimeoutError:
        pass
    return PageReport(_errors(pipe.events), page, result)
