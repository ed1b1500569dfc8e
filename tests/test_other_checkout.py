"""Before/after timings import the checkout they name (``benchmarks/other_checkout.py``): with
the editable install, PYTHONPATH alone would still import this checkout's hydrolab."""
import subprocess
import sys
from pathlib import Path

RUNNER = Path(__file__).resolve().parent.parent / "benchmarks" / "other_checkout.py"
SHOW = "import hydrolab; print(hydrolab.__file__, hydrolab.MARK)\n"


def test_the_named_checkout_is_imported(tmp_path):
    package = tmp_path / "before" / "hydrolab"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("MARK = 'the old checkout'\n")
    script = tmp_path / "show.py"
    script.write_text(SHOW)
    out = subprocess.run([sys.executable, str(RUNNER), str(tmp_path / "before"), str(script)],
                         capture_output=True, text=True, check=True)
    assert out.stdout.split()[0] == str(package / "__init__.py")
    assert "the old checkout" in out.stdout


def test_a_folder_without_the_package_is_refused(tmp_path):
    out = subprocess.run([sys.executable, str(RUNNER), str(tmp_path), str(tmp_path / "x.py")],
                         capture_output=True, text=True)
    assert out.returncode != 0 and "hydrolab/__init__.py" in out.stderr
