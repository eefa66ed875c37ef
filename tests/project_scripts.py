"""Load a script of the checkout (a benchmark catalogue, the notebook builder) as a module, for the
tests that check what it reports; the scripts are not part of the installed package."""
import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load_script(relative_path):
    """The module of ``ROOT / relative_path`` (e.g. ``"benchmarks/control_catalogue.py"``), executed."""
    path = ROOT / relative_path
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
