from collections import Counter

import pytest

from lab4.maze.world import load_world
from lab4.report.entry_errors import EntryError, cells_apart, discrepancy, entry_errors
from lab4.report.task_recording import plan_runs, record_runs


def error(entry, estimate, gps_cell, tied=1, truth_tied=False, cells_off=0, metres=0.0, run=0):
    return EntryError(run, 3, entry, float(entry), estimate, tied, truth_tied, 0.5, (0.0, 0.0),
                      gps_cell, estimate == gps_cell and tied == 1, cells_off, metres)


def test_cells_apart():
    world = load_world('task1')
    assert cells_apart(world, 1, 1) == 0
    assert cells_apart(world, 1, 25) == 8
    assert cells_apart(world, 5, 21) == 8
    assert cells_apart(world, 13, 8) == 1 and cells_apart(world, 13, 19) == 2


def test_discrepancy_figures():
    errors = [error(1, 2, 3, tied=5, truth_tied=True, cells_off=1, metres=1.0),
              error(2, 2, 2, tied=3, truth_tied=True, cells_off=0, metres=0.02),
              error(3, 7, 7, metres=0.02), error(4, 9, 7, cells_off=2, metres=2.0),
              error(1, 7, 7, metres=0.01, run=1), error(5, 8, 7, cells_off=2, metres=1.0)]
    stats = discrepancy(errors)
    assert (stats.entries, stats.correct, stats.wrong, stats.tied_wrong) == (6, 2, 4, 2)
    assert stats.cells_off == Counter({0: 3, 1: 1, 2: 2})
    assert stats.metres[0] == pytest.approx(0.51) and stats.metres[2] == pytest.approx(2.0)
    assert stats.where == [(7, 2, 4), (2, 1, 1), (3, 1, 1)]    # most wrong first
    assert stats.by_entry == Counter({1: 1, 2: 1, 4: 1, 5: 1})


def test_entry_errors_follow_the_tasks_verdicts():
    plan = plan_runs('2', 'task2', 'cell:3,cell:17', 0, 'noisy')
    runs = record_runs(plan)
    errors = entry_errors(plan.kind, plan.world, runs)
    entries = [b.entry for run in runs for b in run.blocks]
    assert len(errors) == len(entries)
    for e, entry in zip(errors, entries):
        assert e.correct == plan.kind.is_correct(entry)
        assert e.estimate == entry.posterior_best[0] and e.tied == len(entry.posterior_best)
        assert (e.cells_off == 0) == (e.estimate == entry.gps_cell)
        if e.correct:
            assert e.metres_off < 0.2
