"""A benchmark's other checkout (``--before``/``--baseline``) reads its own assets: an editable install of this
checkout maps ``rollover.assets`` here, so a ``git archive`` of another commit would otherwise serve this
checkout's scripts and styles with its own models (its page then fails in the browser)."""
import shutil
import subprocess
from pathlib import Path

import pytest

from dashboards.testing import other_checkout

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="needs the git checkout")
def test_another_checkout_is_linked_to_its_own_assets(tmp_path):
    archive = subprocess.run(["git", "archive", "HEAD", "rollover", "assets", "pyproject.toml"], cwd=ROOT,
                             capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tmp_path)], input=archive, check=True)
    assert not (tmp_path / "rollover" / "assets").exists()
    assert other_checkout(tmp_path) == tmp_path.resolve()
    assert (tmp_path / "rollover" / "assets").resolve() == (tmp_path / "assets").resolve()
    assert other_checkout(tmp_path) == tmp_path.resolve()  # (again: the link is there)


def test_a_checkout_without_assets_is_refused(tmp_path):
    (tmp_path / "rollover").mkdir()
    (tmp_path / "rollover" / "__init__.py").write_text("")
    shutil.copy(ROOT / "rollover" / "resources.py", tmp_path / "rollover" / "resources.py")
    with pytest.raises((RuntimeError, subprocess.CalledProcessError)):
        other_checkout(tmp_path)
