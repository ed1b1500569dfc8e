"""The interactive notebook served by Voilà as the README starts it, for the browser test and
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


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextmanager
def served(notebook: Path = NOTEBOOK, timeout: float = 60.0):
    """Yield the URL of ``notebook`` served by Voilà on a free local port; RuntimeError when
    Voilà does not answer within ``timeout`` s.  The server is stopped on exit."""
    port = _free_port()
    env = dict(os.environ)
    env["JUPYTER_PATH"] = os.pathsep.join(filter(None, [str(TEMPLATES), env.get("JUPYTER_PATH")]))
    proc = subprocess.Popen([str(VOILA), str(notebook), f"--port={port}", "--no-browser",
                             "--Voila.ip=127.0.0.1", *VOILA_ARGS],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=env)
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.time() + timeout
        while True:
            try:
                urllib.request.urlopen(url, timeout=2)
                break
            except OSError:
                if time.time() > deadline:
                    raise RuntimeError(f"voila did not answer within {timeout:g} s") from None
                time.sleep(0.5)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


def open_page(browser, url: str, setup=None, attempts: int = 2, timeout: float = 45_000):
    """A new page of ``url`` loaded up to its first figure.  Voilà's first page load on a
    fresh server stalls now and then, with its stock ``lab`` template as with ours (measured
    here: 1 in 10 fresh servers each; the kernel runs the notebook, the page never completes);
    a load that does not finish within ``timeout`` ms is abandoned, and tried once more on a
    new page.  ``setup(page)`` runs on each new page before the load (listeners)."""
    from playwright.sync_api import TimeoutError as PageTimeout
    for attempt in range(attempts):
        page = browser.new_page(viewport={"width": 1200, "height": 1600})
        if setup is not None:
            setup(page)
        try:
            page.goto(url, timeout=timeout)
            page.locator(".widget-output img").last.wait_for(timeout=timeout)
            return page
        except PageTimeout:
            page.close()
            if attempt == attempts - 1:
                raise
            print(f"voila: page load {attempt + 1} stalled for {timeout / 1e3:g} s; loading again")
