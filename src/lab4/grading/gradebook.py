"""The gradebook of a grading: the run rows as the runs end (runs.csv), the grade of each
submission by the rubric (grades.csv), and what index.html shows of each (its worst run, the
runs worth watching, the command that replays one, its first run's figures).
"""
import os
import re
import shlex
import time
from collections import Counter

from lab4.common.atomic_file import write_text
from lab4.grading import rubric as rubric_module
from lab4.grading.records import RunStore, csv_text
from lab4.grading.report_page import figures, write_page
from lab4.grading.run_row import COLUMNS as RUN_COLUMNS, run_row
from lab4.grading.sandbox import sandbox_line
from lab4.report.cards import count

TABLES_EVERY_S = 10.0       # runs.csv is rewritten at most this often while runs end
GOAL = {'1': 'full_coverage', '2': 'fifteen_cells'}      # what the time of the extra credit is to
WATCH_LISTED = 12           # runs worth watching named per submission on the page


def replay_command(args, submission, spec):
    """The command that runs it again, in a grader's own shell (not sandboxed), to watch it."""
    world = spec['world'].get('ref') or args_world_path(args, spec['world']['file'])
    words = ['rosrun', 'lab4', 'fairis', os.path.join(submission.path, spec['controller'])
             if os.path.isdir(submission.path) else submission.path, '--world', world,
             '--start', 'index:%d' % (spec['start'] - 1), '--seed', str(spec['seed'] + spec['start']),
             '--max-time', '%g' % spec['max_time']]
    if spec['my_robot']:
        words += ['--my-robot', os.path.join(submission.path, spec['my_robot'])]
    if spec['robot'] != 'auto':
        words += ['--robot', spec['robot']]
    if spec['noise'] != 'default':
        words += ['--noise', spec['noise']]
    return ' '.join(shlex.quote(word) for word in words + ['--ros', '--rviz'])


def args_world_path(args, name):
    for ref in args.world or []:
        if os.path.basename(ref) == name:
            return os.path.abspath(os.path.expanduser(ref))
    return name


def grade_columns(task):
    goal = GOAL[task]
    return (('submission', 'controller', 'robot', 'runs', 'statuses') + rubric_module.ITEMS[task]
            + ('collisions', 'total', 'of', '%s_runs' % goal, 'median_%s_s' % goal, 'estimates_right',
               'gps_reads', 'extra_credit_rank', 'note'))


class Gradebook(object):
    """The state of one grading: the plan, the rows as the runs end, the tables."""

    def __init__(self, args, submissions, worlds, rubric):
        self.args, self.submissions, self.worlds, self.rubric = args, submissions, worlds, rubric
        self.store = RunStore(args.out)
        self.pattern = re.compile(args.estimate_pattern) if args.estimate_pattern else None
        self.world_of = {label: world for label, _, world, _ in worlds}
        self.order = {label: k for k, (label, _, _, _) in enumerate(worlds)}
        self.rows, self.entries = {}, {}
        self.tables_at = 0.0

    def add(self, key, record):
        row, entries = run_row(key, record, self.world_of[key[1]], self.pattern)
        self.rows[key], self.entries[key] = row, entries

    def sorted_rows(self):
        return [self.rows[k] for k in sorted(self.rows, key=lambda k: (k[0], self.order[k[1]], k[2]))]

    def write_runs(self, force=False):
        if force or time.time() - self.tables_at >= TABLES_EVERY_S:
            write_text(os.path.join(self.args.out, 'runs.csv'), csv_text(RUN_COLUMNS, self.sorted_rows()))
            self.tables_at = time.time()

    def by_submission(self):
        rows = {}
        for row in self.sorted_rows():
            rows.setdefault(row['submission'], []).append(row)
        return rows

    def grades(self):
        """grades.csv's rows, in submission order."""
        task, columns = self.args.task, grade_columns(self.args.task)
        goal = GOAL[task]
        rows_of, grades, eligible = self.by_submission(), [], {}
        for s in self.submissions:
            g = dict.fromkeys(columns, '')
            g.update(submission=s.name, controller=s.controller or '', runs=0, total=0.0,
                     note=s.problem or ('placeholder points' if self.rubric['placeholder'] else ''),
                     of=rubric_module.most_points(task, self.rubric))
            rows = rows_of.get(s.name)
            if rows:
                measured = rubric_module.grade(rows, task, self.rubric)
                robots = Counter(r['robot'] for r in rows if r['robot'])
                g.update({item: measured[item] for item in rubric_module.ITEMS[task] + ('collisions', 'statuses', 'gps_reads')})
                g.update(robot=robots.most_common(1)[0][0] if robots else '', runs=len(rows),
                         total=round(measured['total'], 2), estimates_right=measured['estimates'],
                         **{'%s_runs' % goal: measured['goal_runs'], 'median_%s_s' % goal: measured['median_goal_s']})
                eligible[s.name] = measured
            grades.append(g)
        ranks = rubric_module.rank(eligible)
        for g in grades:
            g['extra_credit_rank'] = ranks.get(g['submission'], '')
        return grades

    def page_entries(self, spec_of):
        """Per submission, what index.html shows of it (lab4.grading.report_page.write_page)."""
        task, rows_of, entries = self.args.task, self.by_submission(), []
        for s in self.submissions:
            rows = rows_of.get(s.name)
            if not rows:
                entries.append({'name': s.name, 'note': s.problem or 'no runs'})
                continue
            worst = rubric_module.worst_run(rows, task, self.rubric)
            key = (s.name, worst['world'], worst['start'])
            troubles = ((r, self.trouble(r)) for r in rows)
            watch = ['%s start %d (%s)' % (r['world'], r['start'], why) for r, why in troubles if why]
            first = rows[0]
            first_key = (s.name, first['world'], first['start'])
            entries.append({
                'name': s.name, 'first': first,
                'worst': (worst, rubric_module.run_points(worst, task, self.rubric)['total'],
                          os.path.relpath(self.store.paths(key)[1], self.args.out),
                          replay_command(self.args, s, spec_of[key])),
                'watch': ', '.join(watch[:WATCH_LISTED]) + (' and %d more' % (len(watch) - WATCH_LISTED)
                                                            if len(watch) > WATCH_LISTED else ''),
                'figures': figures(self.args.out, s.name, self.world_of[first['world']], self.entries[first_key],
                                   first, self.store.paths(first_key)[0]),
            })
        return entries

    def write_all(self, specs, sandboxes):
        """runs.csv, grades.csv and index.html of the runs so far; the page's path."""
        self.write_runs(force=True)
        task, grades = self.args.task, self.grades()
        write_text(os.path.join(self.args.out, 'grades.csv'), csv_text(grade_columns(task), grades))
        title = 'Lab 4 Task %s: %s, %s' % (task, count(len(self.submissions), 'submission'), ', '.join(
            '%s (%s)' % (label, count(len(numbers), 'start')) for label, _, _, numbers in self.worlds))
        settings = ['Made by: rosrun lab4 grade %s' % ' '.join(shlex.quote(word) for word in self.args.argv),
                    '%s; --max-time %g s, seed %d + start, noise %s; %s.' % (
                        count(len(self.rows), 'run'), self.args.max_time, self.args.seed, self.args.noise,
                        sandbox_line(sandboxes)),
                    'Rubric points (%s): %s; collisions %g each, at most %g per run. An item is the mean over the '
                    'runs of its points times the share of it a run shows.' % (
                        self.rubric['file'], ', '.join('%s %g' % kv for kv in self.rubric[task].items()),
                        self.rubric['collision_points'], self.rubric['collision_cap'])]
        warning = rubric_module.placeholder_warning(self.rubric)
        if warning:
            settings.insert(0, 'WARNING: %s.' % warning)
        return write_page(self.args.out, title, settings, grade_columns(task), grades, self.page_entries(dict(specs)))

    def trouble(self, row):
        """Why a run is worth watching, or ''."""
        why = []
        if row['status'] != 'ok':
            why.append(row['status'])
        if row['collisions']:
            why.append('%d collisions' % row['collisions'])
        if row['%s_s' % GOAL[self.args.task]] == '':
            why.append('goal missed')
        if self.args.task == '2' and row['needless_revisits']:
            why.append('%d needless revisits' % row['needless_revisits'])
        if row['estimates_correct'] < row['estimates_printed']:
            why.append('%d wrong estimates' % (row['estimates_printed'] - row['estimates_correct']))
        if row['estimates_printed'] < row['entries']:
            why.append('%d of %d entries without an estimate' % (row['entries'] - row['estimates_printed'], row['entries']))
        if row['gps_reads']:
            why.append('reads the GPS or true pose')
        return ', '.join(why)
