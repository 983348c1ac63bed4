"""The CLI's note worker (calc.report.worker): a forked process renders the note of this one.

The note it sends back is the note rendered here; a worker that dies or fails is replaced by
rendering here, and a NoteError in the worker reads as the same NoteError here.
"""

from __future__ import annotations

import io
import os
import signal
import threading
from pathlib import Path

import pytest

pypdf = pytest.importorskip("pypdf")

from calc import check_bridge  # noqa: E402
from calc.report import NoteError, render_note  # noqa: E402
from calc.report import render as render_mod  # noqa: E402
from calc.report.worker import NoteWorker  # noqa: E402

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="the worker forks")


@pytest.fixture
def fixed_date(monkeypatch):
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")


ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def result():
    return check_bridge(ROOT / "examples" / "default.yaml", confirm=False)


def _start(source) -> NoteWorker:
    if threading.active_count() != 1:
        pytest.skip("another thread runs in this process: the worker does not fork")
    w = NoteWorker.start(source)
    assert w is not None
    return w


def _text(pdf: bytes) -> str:
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    return " ".join(" ".join(p.extract_text() or "" for p in reader.pages).split())


def test_worker_note_is_the_note_rendered_here(repo, result, fixed_date):
    w = _start(repo / "examples" / "default.yaml")
    pdf, html = w.render(result, pdf=True, html=True)
    want_pdf, want_html = render_note(result, pdf=True, html=True)
    assert html == want_html
    assert pdf.startswith(b"%PDF-") and _text(pdf) == _text(want_pdf)
    assert not w._process.is_alive()


@pytest.fixture(scope="module")
def confirmed():
    return check_bridge(ROOT / "examples" / "default.yaml")


@pytest.mark.parametrize("worker_ready", [False, True])
def test_sweep_figures_drawn_by_whoever_is_free(
    repo, confirmed, fixed_date, monkeypatch, worker_ready
):
    """A worker still preparing gets the sweep figures drawn here with the result; a worker
    already waiting draws them itself. The note is the note rendered here either way."""
    import time

    from calc.report import worker as worker_mod

    drawn_here = []
    real = worker_mod._figures_here

    def counting(res, conn, claim=None):
        drawn_here.append(1)
        return real(res, conn, claim)

    monkeypatch.setattr(worker_mod, "_figures_here", counting)
    w = _start(repo / "examples" / "default.yaml")
    if worker_ready:
        deadline = time.monotonic() + 120
        while not w._conn.poll() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert w._conn.poll()
    pdf, html = w.render(confirmed, pdf=False, html=True)
    assert html == render_note(confirmed, pdf=False, html=True)[1]
    assert drawn_here == ([] if worker_ready else [1])


def test_without_shared_memory_the_worker_runs_unclaimed(repo, confirmed, fixed_date, monkeypatch):
    """No shared memory for the claim (a restricted machine): the worker still starts, both
    processes may draw the train figures, and the note is the note rendered here."""
    import multiprocessing.context as mpc

    def refuse(self, *args, **kwargs):
        raise OSError("no shared memory")

    monkeypatch.setattr(mpc.BaseContext, "Value", refuse)
    w = _start(repo / "examples" / "default.yaml")
    assert w._claim is None
    pdf, html = w.render(confirmed, pdf=False, html=True)
    assert html == render_note(confirmed, pdf=False, html=True)[1]


def test_train_figures_go_to_whoever_claims_them_first():
    import multiprocessing

    from calc.report import worker as worker_mod

    claim = multiprocessing.get_context("fork").Value("b", worker_mod._FREE)
    assert worker_mod._take(claim, worker_mod._WORKER)
    assert worker_mod._take(claim, worker_mod._WORKER)  # asking again: still its own
    assert not worker_mod._take(claim, worker_mod._CALLER)
    assert worker_mod._take(None, worker_mod._CALLER)  # no claim shared: draw


def test_a_dead_worker_is_replaced_by_rendering_here(repo, result, fixed_date):
    w = _start(repo / "examples" / "default.yaml")
    os.kill(w._process.pid, signal.SIGKILL)
    w._process.join()
    pdf, html = w.render(result, pdf=False, html=True)
    assert pdf is None and html == render_note(result, pdf=False, html=True)[1]


def test_a_note_error_in_the_worker_is_raised_here(repo, result, monkeypatch):
    def broken(html, **_):
        raise NoteError("the note refers to a resource it may not load: x")

    monkeypatch.setattr(render_mod, "render_pdf", broken)  # before the fork: the worker has it
    w = _start(repo / "examples" / "default.yaml")
    with pytest.raises(NoteError, match="may not load: x"):
        w.render(result, pdf=True, html=False)


def test_a_worker_without_a_job_is_stopped_when_closed(repo):
    """(check_bridge failed: the note is not written) close does not wait for the preparation."""
    import time

    w = _start(repo / "examples" / "default.yaml")
    t0 = time.perf_counter()
    w.close()
    assert not w._process.is_alive() and time.perf_counter() - t0 < 2.0


def test_no_fork_while_other_threads_run(repo):
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        assert NoteWorker.start(repo / "examples" / "default.yaml") is None
    finally:
        stop.set()
        t.join()


def test_bad_input_with_a_note_asked_prints_one_line(run_cli, tmp_path):
    """The worker, stopped right after it was started (the input is invalid), says nothing."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("- 1\n- 2\n")
    for _ in range(3):
        r = run_cli([str(bad), "--no-confirm", "-o", "n.pdf"], cwd=tmp_path)
        assert r.returncode == 2
        assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_an_interrupted_render_terminates_the_worker(repo, result):
    """Ctrl-C or SIGTERM while the worker renders: it is stopped, not waited for."""
    w = _start(repo / "examples" / "default.yaml")
    real_send = w._conn.send

    def send_then_interrupt(job):
        real_send(job)
        raise KeyboardInterrupt

    w._conn.send = send_then_interrupt
    with pytest.raises(KeyboardInterrupt):
        w.render(result, pdf=True, html=False)
    assert not w._process.is_alive()
    assert w._process.exitcode == -signal.SIGTERM
