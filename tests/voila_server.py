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
