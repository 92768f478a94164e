"""Helpers of the browser tests: a folder over HTTP, and Debian's Chromium, headless."""

from __future__ import annotations

import contextlib
import functools
import http.server
import io
import re
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["CHROMIUM", "CHROMIUM_ARGS", "chromium", "serve"]

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync",
                 # Videos play muted in the tests; a user gesture is not needed to start them.
                 "--autoplay-policy=no-user-gesture-required"]


class _Quiet(http.server.SimpleHTTPRequestHandler):
    """Quiet, and answers byte ranges (``Range: bytes=a-b``, 206) as a web server does: without
    them Chromium may treat a video as not seekable."""

    def log_message(self, format: str, *args: Any) -> None:
        pass

    def send_head(self) -> Any:
        wanted = re.fullmatch(r"bytes=(\d*)-(\d*)", self.headers.get("Range", "").strip())
        path = Path(self.translate_path(self.path))
        if wanted is None or not path.is_file():
            return super().send_head()
        size = path.stat().st_size
        first_text, last_text = wanted.groups()
        if first_text:
            first, last = int(first_text), int(last_text) if last_text else size - 1
        else:  # "bytes=-N": the last N bytes
            first, last = max(0, size - int(last_text or 0)), size - 1
        last = min(last, size - 1)
        if first > last:
            self.send_error(416, "Requested Range Not Satisfiable")
            return None
        body = path.open("rb")
        body.seek(first)
        self.send_response(206)
        self.send_header("Content-Type", self.guess_type(str(path)))
        self.send_header("Content-Range", f"bytes {first}-{last}/{size}")
        self.send_header("Content-Length", str(last - first + 1))
        self.send_header("Accept-Ranges", "bytes")
        self.end_headers()
        return _Slice(body, last - first + 1)


class _Slice(io.RawIOBase):
    """The first ``length`` bytes of an open file, from where it stands (what copyfile reads)."""

    def __init__(self, file: Any, length: int) -> None:
        self._file, self._left = file, length

    def read(self, size: int = -1) -> bytes:
        size = self._left if size < 0 else min(size, self._left)
        data: bytes = self._file.read(size)
        self._left -= len(data)
        return data

    def close(self) -> None:
        self._file.close()
        super().close()


@contextlib.contextmanager
def serve(folder: Path) -> Iterator[str]:
    """``folder`` over HTTP on localhost (file:// URLs may not load video); yields its URL."""
    handler = functools.partial(_Quiet, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        thread.join()


@contextlib.contextmanager
def chromium(problems: list[str]) -> Iterator[Any]:
    """A page in headless Chromium; console errors, page errors, failed requests and HTTP
    errors are appended to ``problems``."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page()
            page.on("console", lambda m: m.type == "error" and problems.append(m.text))
            page.on("pageerror", lambda e: problems.append(f"page error: {e}"))
            # A media element cancels its open request when it switches to byte ranges or has
            # read enough (net::ERR_ABORTED): that is the player working, not a failure.
            page.on("requestfailed", lambda r: "ERR_ABORTED" not in (r.failure or "")
                    and problems.append(f"failed: {r.url} ({r.failure})"))
            page.on("response", lambda r: r.status >= 400 and problems.append(
                f"HTTP {r.status}: {r.url}"))
            yield page
        finally:
            browser.close()
