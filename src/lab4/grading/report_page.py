"""DIR/index.html: the grades table, a line per submission with its worst run (and the runs worth
watching), and per submission the figures `rosrun lab4 report` draws (estimated versus GPS
positions, where and by how much the estimate was wrong) for its first start.

The figures are those of lab4.tasks.log.plot_positions and lab4.report.lab_report.
plot_discrepancy, from the entries the grader judged (lab4.grading.run_row): the GPS at each cell
entry and the cell the controller printed there. A figure is drawn again only when its run's
record is newer.
"""
import html
import math
import os
from urllib.parse import quote

from lab4.common.atomic_file import write_text
from lab4.report.entry_errors import EntryError, cells_apart
from lab4.report.lab_report import plot_discrepancy
from lab4.tasks.log import plot_positions

PAGE = 'index.html'
STYLE = ('body{font-family:sans-serif;margin:1.5em;max-width:1400px}table{border-collapse:collapse;font-size:13px}'
         'td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}td.l,th.l{text-align:left}'
         'tr.bad td{background:#fff0f0}img{max-width:48%;margin:4px}code{font-size:12px}'
         'li{margin:3px 0}')


def entry_errors(world, entries, start_cell):
    """lab4.report.entry_errors.EntryError rows of the entries with a printed estimate."""
    rows = []
    for e in entries:
        if e.estimate is None:
            continue
        centre = world.cell_center(e.estimate)
        rows.append(EntryError(0, start_cell, e.index + 1, e.sim_time, e.estimate, 1, False, math.nan, e.gps,
                               e.cell, e.estimate == e.cell, cells_apart(world, e.estimate, e.cell),
                               math.hypot(centre[0] - e.gps[0], centre[1] - e.gps[1])))
    return rows


def _fresh(path, than):
    return os.path.exists(path) and os.path.getmtime(path) >= os.path.getmtime(than)


def figures(folder, name, world, entries, row, record_path):
    """The two figures of a submission's first run, drawn when missing or older than its record;
    their file names (relative to `folder`); none when the run printed no estimate."""
    errors = entry_errors(world, entries, row['start_cell'])
    if not errors:
        return []
    os.makedirs(os.path.join(folder, 'figures'), exist_ok=True)
    title = '%s, %s start %d' % (name, row['world'], row['start'])
    found = []
    for kind in ('positions', 'discrepancy'):
        rel = os.path.join('figures', '%s-%s.png' % (name, kind))
        path = os.path.join(folder, rel)
        if not _fresh(path, record_path):
            if kind == 'positions':         # both written whole (lab4.common.atomic_file)
                plot_positions(path, world, [world.cell_center(e.estimate) for e in errors], [e.gps for e in errors],
                               [e.correct for e in errors], '%s: printed estimate vs GPS' % title)
            else:
                plot_discrepancy(path, world, errors, '%s: %d entries with an estimate' % (title, len(errors)))
        found.append(rel)
    return found


def _table(columns, rows, bad=lambda row: False):
    head = ''.join('<th class="l">%s</th>' % html.escape(c) if k == 0 else '<th>%s</th>' % html.escape(c)
                   for k, c in enumerate(columns))
    body = []
    for row in rows:
        cells = ''.join('<td>%s</td>' % html.escape(str(row[c])) if isinstance(row[c], (int, float)) and k
                        else '<td class="l">%s</td>' % html.escape(str(row[c])) for k, c in enumerate(columns))
        body.append('<tr%s>%s</tr>' % (' class="bad"' if bad(row) else '', cells))
    return '<table><tr>%s</tr>\n%s\n</table>' % (head, '\n'.join(body))


def write_page(folder, title, settings, grade_columns, grades, submissions):
    """Write DIR/index.html. `grades`: grades.csv's rows; `submissions`: per submission in order a
    dict with name, worst (its worst run: row, points, output file, command), watch (runs worth
    watching, as text), figures (file names) and first (its first run's row)."""
    parts = ['<!DOCTYPE html><html><head><meta charset="utf-8"><title>%s</title><style>%s</style></head><body>'
             % (html.escape(title), STYLE), '<h1>%s</h1>' % html.escape(title)]
    parts += ['<p%s>%s</p>' % (' style="color:#b00000;font-weight:bold"' if line.startswith('WARNING') else '',
                               html.escape(line)) for line in settings]
    parts += ['<h2>Grades</h2>', _table(grade_columns, grades, bad=lambda g: g['total'] < 0.5 * g['of']),
              '<p>Files: <a href="grades.csv">grades.csv</a>, <a href="runs.csv">runs.csv</a> (a row per run), '
              'runs/ (each run\'s record and output).</p>', '<h2>Worst run of each submission</h2><ul>']
    for s in submissions:
        if not s.get('worst'):
            parts.append('<li><b>%s</b>: %s</li>' % (html.escape(s['name']), html.escape(s['note'])))
            continue
        row, points, output, command = s['worst']
        parts.append('<li><b>%s</b>: %s start %d (cell %s): <b>%s</b> %s; %.1f points; %d collisions, %d of %d cells, '
                     'estimates %d/%d right; <a href="%s">its output</a>; to see it: <code>%s</code>%s</li>'
                     % (html.escape(s['name']), html.escape(row['world']), row['start'], row['start_cell'],
                        html.escape(row['status']), html.escape(row['detail']), points, row['collisions'],
                        row['cells_visited'], row['cells_total'], row['estimates_correct'], row['estimates_printed'],
                        html.escape(quote(output)), html.escape(command),
                        '<br>worth watching: %s' % html.escape(s['watch']) if s['watch'] else ''))
    parts.append('</ul><h2>First start of each submission</h2>')
    for s in submissions:
        if s.get('first'):
            first = s['first']
            parts.append('<h3>%s: %s start %d (cell %s), %s, %d entries, %d estimates printed, %d right</h3>'
                         % (html.escape(s['name']), html.escape(first['world']), first['start'], first['start_cell'],
                            html.escape(first['status']), first['entries'], first['estimates_printed'],
                            first['estimates_correct']))
            parts += ['<img src="%s" alt="%s">' % (html.escape(quote(f)), html.escape(os.path.basename(f)))
                      for f in s['figures']]
            if not s['figures']:
                parts.append('<p>No estimate printed: no figures.</p>')
    parts.append('</body></html>\n')
    path = os.path.join(folder, PAGE)
    write_text(path, '\n'.join(parts))
    return path
