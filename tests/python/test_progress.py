"""The stage progress: time left from the work done, the lines without a terminal, the bar on a
terminal, and refused misuse."""

import pytest
from mrseat import progress


class Clock:
    """A `time.perf_counter` the test moves."""

    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


@pytest.fixture
def clock(monkeypatch):
    c = Clock()
    monkeypatch.setattr(progress.time, "perf_counter", c)
    return c


def test_duration_reads_as_a_person_would():
    assert progress.duration(44.6) == "45 s"
    assert progress.duration(89) == "89 s"
    assert progress.duration(90) == "2 min"
    assert progress.duration(12 * 60 + 10) == "12 min"
    assert progress.duration(65 * 60) == "1 h 05 min"


def test_time_left_follows_the_work_not_the_count(clock, capsys, monkeypatch):
    monkeypatch.setattr(progress.sys.stderr, "isatty", lambda: False)
    with progress.Bar("ceiling", 3, "runs", [4.0, 1.0, 1.0]) as bar:
        assert bar.left() is None
        clock.now += 40.0
        bar.update(work=4.0)  # two thirds of the work in 40 s: 20 s left, not 80
        assert bar.left() == pytest.approx(20.0)
        bar.write("ceiling long run: done")
        clock.now += 10.0
        bar.update(work=1.0)
        bar.write("ceiling short run: done")
        clock.now += 10.0
        bar.update(work=1.0)
        bar.write("ceiling last run: done")
    lines = capsys.readouterr().out.splitlines()
    assert lines == [
        "ceiling long run: done  [1/3 runs, ~20 s left]",
        "ceiling short run: done  [2/3 runs, ~10 s left]",
        "ceiling last run: done",
        "ceiling: 3 of 3 runs in 60.0 s",
    ]


def test_on_workers_the_time_running_items_had_counts_as_done(
    clock, capsys, monkeypatch
):
    # Two workers, four runs of 100 s: when the first ends the second has run as long, so
    # 100 s are left (two more runs, one per worker), not the 300 s of the count alone.
    monkeypatch.setattr(progress.sys.stderr, "isatty", lambda: False)
    with progress.Bar("optimum", 4, "runs", workers=2) as bar:
        clock.now += 100.0
        bar.update(busy=100.0)
        assert bar.left() == pytest.approx(100.0)
        bar.write("optimum a: ok")
        bar.update(busy=100.0)
        assert bar.left() == pytest.approx(100.0)
        clock.now += 100.0
        bar.update(busy=100.0)
        assert bar.left() == pytest.approx(0.0)
        bar.update(busy=100.0)
    lines = capsys.readouterr().out.splitlines()
    assert lines == [
        "optimum a: ok  [1/4 runs, ~2 min left]",
        "optimum: 4 of 4 runs in 200.0 s",
    ]


def test_a_count_bar_without_a_terminal_prints_one_line(clock, capsys, monkeypatch):
    monkeypatch.setattr(progress.sys.stderr, "isatty", lambda: False)
    with progress.Bar("sweep", 10, "runs") as bar:
        clock.now += 5.0
        bar.update(4)
        assert bar.left() == pytest.approx(7.5)
        clock.now += 5.0
        bar.update(6)
    captured = capsys.readouterr()
    assert captured.out == "sweep: 10 of 10 runs in 10.0 s\n"
    assert captured.err == ""


def test_on_a_terminal_the_bar_shows_the_count(capsys, monkeypatch):
    monkeypatch.setattr(progress.sys.stderr, "isatty", lambda: True)
    with progress.Bar("optimum", 2, "runs", [3.0, 1.0]) as bar:
        bar.update(work=3.0)
        bar.write("optimum a: ok")
        bar.update(work=1.0)
    captured = capsys.readouterr()
    assert "optimum a: ok" in captured.out
    assert "2/2 runs" in captured.err
    assert "100%" in captured.err


def test_misuse_is_refused():
    with pytest.raises(ValueError, match="3 positive costs"):
        progress.Bar("x", 3, "runs", [1.0, 2.0])
    with pytest.raises(ValueError, match="positive costs"):
        progress.Bar("x", 2, "runs", [1.0, 0.0])
    with pytest.raises(ValueError, match="workers must be"):
        progress.Bar("x", 2, "runs", workers=0)
    with (
        progress.Bar("x", 2, "runs", workers=2) as bar,
        pytest.raises(ValueError, match="names its seconds"),
    ):
        bar.update()
    with (
        progress.Bar("x", 2, "runs", [1.0, 1.0]) as bar,
        pytest.raises(ValueError, match="names its work"),
    ):
        bar.update()
