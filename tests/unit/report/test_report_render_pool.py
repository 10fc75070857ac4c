"""The report's figures drawn in forked processes are the same bytes as drawn in one process."""
from __future__ import annotations

import multiprocessing
import os

import numpy as np
import pytest

from rvw_framework.report import render_pool
from rvw_framework.report.html import HtmlReport
from rvw_framework.report.style import figure_bytes, new_figure

needs_fork = pytest.mark.skipif("fork" not in multiprocessing.get_all_start_methods(), reason="no fork here")


def _figures(n: int):
    figs = []
    for k in range(n):
        fig = new_figure(4.0, 3.0)
        ax = fig.add_subplot()
        x = np.linspace(0.0, 1.0, 50)
        ax.plot(x, np.sin((k + 1) * 3.0 * x), label=f"curve {k}")
        ax.set_title(f"figure {k}")
        ax.legend()
        figs.append(fig)
    return figs


@needs_fork
def test_parallel_drawing_gives_the_serial_bytes_in_order():
    figs = _figures(7)
    serial = [figure_bytes(f, "png") for f in figs]
    drawn = render_pool.render_figures(figs, ("png",), processes=2)
    assert [d["png"] for d in drawn] == serial
    assert len(set(serial)) == 7  # the figures differ, so the order is checked


@needs_fork
def test_a_child_that_dies_leaves_its_figures_to_the_parent(monkeypatch):
    figs = _figures(6)
    serial = [figure_bytes(f, "png") for f in figs]
    monkeypatch.setattr(render_pool, "_child", lambda *a: os._exit(3))
    drawn = render_pool.render_figures(figs, ("png",), processes=2)
    assert [d["png"] for d in drawn] == serial


def test_few_figures_or_one_process_draw_here(monkeypatch):
    called = []
    monkeypatch.setattr(render_pool, "_child", lambda *a: called.append(a))
    figs = _figures(2)  # below MIN_FIGURES_PER_PROCESS per process: no fork
    assert [d["png"] for d in render_pool.render_figures(figs, ("png",), processes=4)] == \
        [figure_bytes(f, "png") for f in figs]
    monkeypatch.setenv("RVW_REPORT_PROCESSES", "1")
    assert render_pool.default_processes() == 1
    render_pool.render_figures(_figures(6), ("png", "svg"))
    assert called == []


def test_bad_process_count_is_named(monkeypatch):
    for bad in ("two", "0", "-2"):  # 0 or fewer used to pass silently as 1
        monkeypatch.setenv("RVW_REPORT_PROCESSES", bad)
        with pytest.raises(ValueError, match=f"RVW_REPORT_PROCESSES.*'{bad}'"):
            render_pool.default_processes()


def test_report_page_draws_figures_when_rendered(tmp_path):
    rep = HtmlReport("t", figures_dir=tmp_path / "figs", svg=True)
    rep.section("a", "A")
    figs = _figures(4)
    expected = [figure_bytes(f, "png") for f in figs]
    for k, f in enumerate(figs):
        rep.figure(f, f"f{k}", caption=f"caption {k}")
    assert rep.figure_files == []  # nothing drawn before the page is rendered
    page = rep.render()
    assert page.count("<img ") == 4 and "caption 3" in page
    assert [(tmp_path / "figs" / f"f{k}.png").read_bytes() for k in range(4)] == expected
    assert all(b"<svg" in (tmp_path / "figs" / f"f{k}.svg").read_bytes()[:500] for k in range(4))
    assert len(rep.figure_files) == 8
    assert rep.render().count("<img ") == 4  # a second render draws nothing again


@needs_fork
def test_a_child_that_hangs_is_given_up_and_its_figures_drawn_here(monkeypatch):
    import time
    figs = _figures(6)
    serial = [figure_bytes(f, "png") for f in figs]
    monkeypatch.setattr(render_pool, "_child", lambda *a: time.sleep(60))
    monkeypatch.setattr(render_pool, "CHILD_TIMEOUT_S", 1.0)
    t0 = time.perf_counter()
    drawn = render_pool.render_figures(figs, ("png",), processes=2)
    assert [d["png"] for d in drawn] == serial and time.perf_counter() - t0 < 30


def test_no_fork_while_other_threads_run(monkeypatch):
    import threading
    stop = threading.Event()
    t = threading.Thread(target=stop.wait, daemon=True)
    t.start()
    try:
        monkeypatch.setattr(render_pool.multiprocessing, "get_context",
                            lambda *a: (_ for _ in ()).throw(AssertionError("forked with a thread running")))
        figs = _figures(6)
        assert [d["png"] for d in render_pool.render_figures(figs, ("png",), processes=2)] == \
            [figure_bytes(f, "png") for f in figs]
    finally:
        stop.set()
        t.join()
