"""The session fixtures that build a report once per test run (tests/conftest.py): under pytest-xdist the first
worker builds it in the run's shared folder and the other reads the same bytes; alone, a process builds its own."""
import conftest


class _Factory:
    """What the fixtures use of pytest's tmp_path_factory, for a worker whose own folder is ``base``."""

    def __init__(self, base):
        self.base = base
        base.mkdir(parents=True, exist_ok=True)

    def getbasetemp(self):
        return self.base

    def mktemp(self, name):
        path = self.base / f"{name}0"
        path.mkdir()
        return path


def test_the_workers_of_one_run_build_once_and_read_the_same_text(tmp_path, monkeypatch):
    builds = []

    def build():
        builds.append(1)
        return "<p>é\r\n</p>"  # non-ASCII and a CR LF: read back exactly

    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    first = conftest._text_once_per_run(_Factory(tmp_path / "popen-gw0"), "report", build)
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw1")
    second = conftest._text_once_per_run(_Factory(tmp_path / "popen-gw1"), "report", build)
    assert first == second == "<p>é\r\n</p>" and len(builds) == 1
    # another name is another build
    assert conftest._text_once_per_run(_Factory(tmp_path / "popen-gw1"), "other", lambda: "x") == "x"


def test_a_process_without_xdist_builds_its_own(tmp_path, monkeypatch):
    monkeypatch.delenv("PYTEST_XDIST_WORKER", raising=False)
    builds = []
    for worker in ("a", "b"):
        text = conftest._text_once_per_run(_Factory(tmp_path / worker), "report", lambda: builds.append(1) or "t")
        assert text == "t"
    assert len(builds) == 2
