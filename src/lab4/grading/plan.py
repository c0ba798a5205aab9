"""The plan of a grading (lab4.grading.command): the worlds and their starts, checked; the
SUBMISSIONS and --out folders, checked; and a run spec per submission x world x start.

A run spec is a plain dict (it travels to Dask workers): the submission's name, files and their
digest, its controller and my_robot, the world (a package world's name, or a file's name and
content), the start number, the robot, --max-time, the seed, the noise, the limits and the
sandbox wanted. lab4.grading.run.execute_run runs one; lab4.grading.records.fingerprint hashes
what its outcome depends on.
"""
import os

from lab4.common.atomic_file import write_text
from lab4.fairis.world_lookup import SAME_MAZE
from lab4.grading.limits import Limits
from lab4.grading.submissions import digest
from lab4.maze.robots import ROSBOT
from lab4.maze.world import default_world, load_world, world_file_path
from lab4.tasks.batch import parse_starts, start_poses

PACKAGE_WORLD_LABELS = {name: xml[:-4] for xml, name in SAME_MAZE.items()}   # task1 -> maze7


class GradeError(Exception):
    """Bad input found after parsing; the message is one line."""


def world_label(ref):
    """A world's name in the tables: a file's stem, a package world's FAIRIS twin (task1: maze7)."""
    path = world_file_path(ref)
    if path is not None:
        return os.path.splitext(os.path.basename(path))[0]
    return PACKAGE_WORLD_LABELS.get(ref, ref)


def plan_worlds(args):
    """[(label, spec world dict, World, start numbers)], checked."""
    worlds, labels = [], set()
    for ref in args.world or [default_world(args.task)]:
        ref = os.path.expanduser(ref)
        world = load_world(ref)
        world.require_grid('Task %s' % args.task)
        world.require_starts()
        numbers = parse_starts(args.starts, len(world.starts))
        start_poses(world, numbers, ROSBOT)         # the larger footprint: a start either robot can use
        label = world_label(ref)
        if label in labels:
            raise GradeError('--world: two worlds are called %s' % label)
        labels.add(label)
        path = world_file_path(ref)
        if path is not None:
            with open(path, 'rb') as f:
                spec = {'file': os.path.basename(path), 'content': f.read()}
        else:
            spec = {'ref': ref}
        worlds.append((label, spec, world, numbers))
    return worlds


def check_folders(submissions, out):
    """One line for a SUBMISSIONS or --out that cannot be used; --out is made."""
    if not os.path.exists(submissions):
        raise GradeError('SUBMISSIONS %s: no such folder' % submissions)
    if not os.path.isdir(submissions):
        raise GradeError('SUBMISSIONS %s: not a folder' % submissions)
    a, b = os.path.realpath(submissions), os.path.realpath(out)
    if os.path.commonpath([a, b]) in (a, b):
        raise GradeError('--out %s and SUBMISSIONS %s: one is inside the other (the grades would be graded, or '
                         'overwrite submissions); give an --out outside it' % (out, submissions))
    try:
        if os.path.exists(out) and not os.path.isdir(out):
            raise OSError('it is a file')
        os.makedirs(out, exist_ok=True)
        write_text(os.path.join(out, '.writable'), '')
        os.remove(os.path.join(out, '.writable'))
    except OSError as err:
        raise GradeError('--out %s cannot be written: %s' % (out, err.strerror or err))


def limits_of(args):
    return Limits(wall_s=args.wall_limit, stall_s=args.stall_limit, memory_mb=args.memory,
                  output_mb=args.output, processes=args.processes)


def run_specs(args, submissions, worlds, limits):
    """[(key, spec)] of every run, in table order."""
    runs = []
    for s in submissions:
        if not s.controller:
            continue
        for label, world_spec, _, numbers in worlds:
            for number in numbers:
                spec = {'submission': s.name, 'files': s.files, 'digest': digest(s.files),
                        'controller': s.controller, 'my_robot': s.my_robot, 'world': world_spec,
                        'start': number, 'robot': args.robot, 'max_time': args.max_time, 'seed': args.seed,
                        'noise': args.noise, 'limits': limits._asdict(), 'sandbox': args.sandbox}
                runs.append(((s.name, label, number), spec))
    return runs
