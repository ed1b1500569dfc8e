"""The interactive notebook served by Voilà as the course page (docs/course.md) starts it, for the browser test and
the browser latency benchmark: the project template ``hydrolab``
(share/jupyter/voila/templates/hydrolab, found through JUPYTER_PATH), no template override,
and no JupyterLab extensions that only make sense in JupyterLab (installed in the same
environment for `make lab` and `make student`, nbgrader's and notebook's lab extensions fail
to load in Voilà's page: "Shared module @jupyterlab/filebrowser doesn't exist in shared
scope")."""
from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK = ROOT / "notebooks" / "12_interactive.ipynb"
TEMPLATES = ROOT / "share" / "jupyter"
VOILA = Path(sys.executable).parent / "voila"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]
VOILA_ARGS = ["--template=hydrolab", "--VoilaConfiguration.allow_template_override=NO",
              '--VoilaConfiguration.extension_denylist=["@jupyter/nbgrader",'
              ' "@jupyter-notebook/lab-extension"]']

# the live figure of the interactive notebook: the image widget whose bytes a slider move
# swaps (its ``src`` a blob: URL made anew for each picture)
FIGURE = "img.widget-image"
# true once the live figure's source differs from the one given
CHANGED = ("s => { const i = [...document.querySelectorAll('" + FIGURE + "')].pop();"
           " return i && i.src !== s; }")

# what the readiness probe asks for: a file of the template, served without a kernel (a probe
# of the page itself would run the notebook in a kernel of its own, beside the browser's)
PROBE = "voila/templates/hydrolab/static/index.css"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """``notebook`` served by Voilà on a free local port: :attr:`url`, :meth:`restart`,
    :meth:`stop`.  RuntimeError when Voilà does not answer within ``timeout`` s."""

    def __init__(self, notebook: Path = NOTEBOOK, timeout: float = 60.0):
        self.notebook, self.timeout, self.proc = notebook, timeout, None
        self.restart()

    def restart(self) -> None:
        """Stop the server (if any) and start a fresh one: a new process, port and kernel."""
        self.stop()
        port = _free_port()
        env = dict(os.environ)
        env.pop("HYDROLAB_HEADLESS", None)            # a student's page: the sliders open their widgets
        env["JUPYTER_PATH"] = os.pathsep.join(filter(None, [str(TEMPLATES), env.get("JUPYTER_PATH")]))
        self.proc = subprocess.Popen([str(VOILA), str(self.notebook), f"--port={port}",
                                      "--no-browser", "--Voila.ip=127.0.0.1", *VOILA_ARGS],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                     cwd=ROOT, env=env)
        self.url = f"http://127.0.0.1:{port}/"
        deadline = time.time() + self.timeout
        while True:
            try:
                urllib.request.urlopen(self.url + PROBE, timeout=2)
                return
            except OSError:
                if time.time() > deadline:
                    self.stop()
                    raise RuntimeError(f"voila did not answer within {self.timeout:g} s") from None
                time.sleep(0.5)

    def stop(self) -> None:
        if self.proc is None:
            return
        self.proc.terminate()
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
        self.proc = None


@contextmanager
def served(notebook: Path = NOTEBOOK, timeout: float = 60.0):
    """Yield a :class:`Server` of ``notebook``; it is stopped on exit."""
    server = Server(notebook, timeout)
    try:
        yield server
    finally:
        server.stop()


def open_page(browser, server: Server, setup=None, attempts: int = 6, timeout: float = 25_000):
    """A new page of ``server`` loaded up to its first figure.  Voilà's page load stalls now
    and then for good: the kernel and the server both idle, the page on "Executing 10 of 29".
    Measured here with two processes spinning on the two cores: 8 stalls in 10 fresh servers
    (7 in 10 with ipykernel 6, 5 in 10 with progressive rendering, 6 in 8 with a preheated
    kernel); beside the test suite, 5 in the first 9; idle, none in 7.  A load that
    completes shows its figure in 5 s idle, 8-17 s busy.  A load that has not shown it
    within ``timeout`` ms (25 s: 1.5 times the slowest completed load measured; a stall cost
    40 s before, and a whole run of the suite met two or three) is abandoned and tried again
    on a fresh server (a new page on the
    same server stalled again); at the suite's rate of stalls (5 in 9), six attempts all stall
    about once in 36 runs, four about once in 11.  ``setup(page)`` runs on each new page
    before the load."""
    from playwright.sync_api import TimeoutError as PageTimeout
    for attempt in range(attempts):
        page = browser.new_page(viewport={"width": 1200, "height": 1600})
        if setup is not None:
            setup(page)
        try:
            page.goto(server.url, timeout=timeout, wait_until="commit")
            page.locator(FIGURE).last.wait_for(timeout=timeout)
            return page
        except PageTimeout:
            page.close()
            if attempt == attempts - 1:
                raise
            print(f"voila: page load {attempt + 1} stalled for {timeout / 1e3:g} s; "
                  "loading again from a fresh server")
            server.restart()
