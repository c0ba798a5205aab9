"""The trusted side of a run: the simulator and the run's record, outside the sandbox.

    python3 -m lab4.grading.sim_host RUN_DIR/stage/host.json

A child of the grading worker (lab4.grading.run), never of the sandbox: it runs only the package's
code. It keeps a FAIRIS session of its own (lab4.fairis.session: the world, the simulated robot at
the run's start, its clock, cells, collisions and reads of the truth) and answers the sandboxed
controller's requests over the pipe (lab4.grading.sim_wire). After every step it follows the robot's
cell stays from the true position (lab4.grading.cell_stays) and writes the heartbeat the grader
watches; the text the controller printed arrives before each request and its lines are kept with
this side's time and stay. When the pipe ends (the controller finished, died or was stopped) it
writes the result, the record the grader uses, into a file only the grader and it can reach.
Bytes on the pipe that are not the protocol end the run with an error of its own.
"""
import json
import os
import signal
import socket
import sys
import traceback

import numpy as np

from lab4.fairis.runner import in_process, parse_noise
from lab4.fairis.session import RunAborted, RunOptions, Session, SimulationOver
from lab4.grading.cell_stays import CellStays
from lab4.grading.limits import MB, Limits
from lab4.grading.run_entry import die_with
from lab4.grading.sim_wire import (CONTROLLER_STATUSES, FINISH, FRAME_ID, GO_TO_START, PLACE, START, STARTING, STEP,
                                   STEPPING, TELEPORT, TRUTH, TRUTH_KINDS, ProtocolError, Reader, read_request, reply)
from lab4.maze.drive import clamp_wheel_velocity
from lab4.maze.robot_api import TIMESTEP_MS
from lab4.maze.robots import ROBOTS
from lab4.maze.simulation import STEP_SECONDS
from lab4.maze.state_bytes import pack_simulation

DETAIL_CHARS = 2000


class RunRecord(object):
    """What the run has done so far, and the result file it becomes."""

    def __init__(self, spec):
        self.spec = spec
        self.limits = Limits(**spec['limits'])
        self.text_left = self.limits.output_mb * MB     # the lines kept stop where the output does
        self.session = self.stays = None
        self.lines = []
        self.pending = ''

    def watch(self, session):
        """After every step (lab4.fairis.session.Session's watch)."""
        if self.stays is None:
            self.session, self.stays = session, CellStays(session.world)
        x, y = session.robot.get_gps()[:2]
        now = session.time()
        self.stays.update(now, x, y)
        os.pwrite(self.spec['heartbeat_fd'], ('%15.3f\n' % now).encode(), 0)

    def printed(self, text):
        """Text the controller printed on stdout since its request before: its lines, now."""
        if not text or self.text_left <= 0:
            return
        self.text_left -= len(text)
        self.pending += text[:max(0, len(text) + self.text_left)].decode('utf-8', 'replace')
        *lines, self.pending = self.pending.split('\n')
        for line in lines:
            if self.session is not None:
                self.lines.append([round(self.session.time(), 3), self.stays.current, line])
            else:
                self.lines.append([0.0, None, line])

    def finish(self, status, detail, outcome=None):
        """Write the result and end this process. A status None: the controller's process gave no
        account of its end (the grader reads it from the sandbox's exit status)."""
        session = self.session
        robot = session.robot if session else None
        result = {
            'status': status, 'detail': detail, 'outcome': outcome,
            'robot': session.model.name if session and session.model else None,
            'world': session.world.name if session and session.world else None,
            'sim_time_s': round(session.time(), 3) if session else 0.0,
            'collisions': robot.get_collision_count() if robot else 0,
            'truth_reads': dict(session.truth_reads) if session else {},
            'stays': [[cell, round(t0, 3), round(t1, 3), round(x, 4), round(y, 4)]
                      for cell, t0, t1, x, y in (self.stays.stays if self.stays else [])],
            'lines': self.lines,
        }
        with os.fdopen(self.spec['result_fd'], 'w') as f:
            json.dump(result, f)
        sys.stderr.flush()
        os._exit(0)


def _controller_end(body):
    """(status, detail, outcome) of a FINISH: the controller's own account of its end, which it
    could give honestly whatever it did; ProtocolError when it is not one."""
    try:
        end = json.loads(body.decode('utf-8'))
    except ValueError:
        raise ProtocolError('a finish that is not JSON')
    if not (isinstance(end, dict) and end.get('status') in CONTROLLER_STATUSES and isinstance(end.get('detail'), str)
            and (end.get('outcome') is None or isinstance(end['outcome'], str))):
        raise ProtocolError('a finish that is not a status and a detail')
    return end['status'], end['detail'][:DETAIL_CHARS], end['outcome'] and end['outcome'][:DETAIL_CHARS]


def _wheels(session, data):
    """Set the wheel velocities of a request's bytes, clamped to the robot's maximum."""
    model = session.use_model()
    wheels = np.frombuffer(data, dtype='<f8') if len(data) % 8 == 0 else None
    if wheels is None or wheels.size != len(model.wheel_names) or not np.isfinite(wheels).all():
        raise ProtocolError('wheel velocities that are not %d finite numbers' % len(model.wheel_names))
    for wheel, velocity in enumerate(wheels):
        session.set_wheel(wheel, clamp_wheel_velocity(velocity, model.max_wheel_velocity)[0])


class Host(object):
    """The session and the record of one run, answering its controller's requests."""

    def __init__(self, spec, record):
        self.spec, self.record = spec, record
        options = RunOptions(world=spec['world'], worlds_dir=None, start=spec['start'], seed=spec['seed'],
                             noise=parse_noise(spec['noise']), max_time=spec['max_time'], explicit_robot=False)
        self.session = Session(options, ROBOTS['rosbot'], in_process, say=lambda text: None, watch=record.watch)
        self.max_steps = int(round(spec['max_time'] / STEP_SECONDS)) + 1
        self.wheels = None              # the bytes of the wheel velocities set last

    def state(self, omit=0):
        return pack_simulation(self.session.robot.sim, FRAME_ID, omit, truth=False)

    def answer(self, kind, body):
        """The reply to one request (bytes), after what it asks is done."""
        session = self.session
        if kind != START and session.robot is None:
            raise ProtocolError('a request before the robot was made')
        if kind == START:
            if session.robot is not None or len(body) < STARTING.size:
                raise ProtocolError('a second start' if session.robot is not None else 'a start cut short')
            steps, n_wheels = STARTING.unpack_from(body)
            name = body[STARTING.size + 8 * n_wheels:].decode('ascii', 'replace')
            if name not in ROBOTS:
                raise ProtocolError('a start of robot %r' % name[:40])
            session.use_model(ROBOTS[name])
            _wheels(session, body[STARTING.size:STARTING.size + 8 * n_wheels])
            session.pending_steps = min(steps, self.max_steps)
            session.sim()
            return self.state()
        if kind == STEP:
            if len(body) < STEPPING.size:
                raise ProtocolError('a step cut short')
            steps, omit = STEPPING.unpack_from(body)
            if body[STEPPING.size:] != self.wheels:
                self.wheels = body[STEPPING.size:]
                _wheels(session, self.wheels)
            if steps:
                session.step(min(steps, self.max_steps) * TIMESTEP_MS)
            return self.state(omit if steps else 0)
        if kind == TELEPORT:
            if len(body) != PLACE.size:
                raise ProtocolError('a teleport that is not three numbers')
            x, y, theta = (None if v != v else v for v in PLACE.unpack(body))     # NaN: keep
            session.teleport(x, y, theta, call='teleport')
            return self.state()
        if kind == GO_TO_START:
            session.move_to_start()
            return self.state()
        if kind == TRUTH:
            if len(body) != 1 or body[0] >= len(TRUTH_KINDS):
                raise ProtocolError('a read of no truth the simulator has')
            value = session.read_truth(TRUTH_KINDS[body[0]])
            return PLACE.pack(*(value if value is not None else (float('nan'),) * 3))
        raise ProtocolError('a request of kind %d' % kind)

    def serve(self, sock):
        """Answer requests until the pipe ends; then the record (never returns)."""
        record, reader = self.record, Reader(sock)
        while True:
            try:
                message = read_request(reader, record.limits.output_mb * MB)
                if message is None:
                    record.finish(None, '')
                kind, text, body = message
                record.printed(text)
                if kind == FINISH:
                    record.finish(*_controller_end(body))
                reply(sock, self.answer(kind, body))
            except ProtocolError as err:
                record.finish('error', "its process broke the grader's simulator protocol (%s)" % err)
            except SimulationOver:
                record.finish('ok', 'was stopped by force: it went on after the simulation had ended')
            except RunAborted as err:
                record.finish('error', str(err))
            except OSError:
                record.finish(None, '')     # the pipe broke: the controller's process ended
            except Exception as err:        # a request the simulator failed on: that run's error, not the grading's
                traceback.print_exc()
                record.finish('error', "the grader's simulator failed on its request (%s: %s)"
                              % (type(err).__name__, str(err).strip().splitlines()[0][:200] if str(err).strip() else ''))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    with open(argv[0]) as f:
        spec = json.load(f)
    die_with(spec['grader_pid'])
    record = RunRecord(spec)
    signal.signal(signal.SIGTERM, lambda number, frame: record.finish(None, ''))
    Host(spec, record).serve(socket.socket(fileno=spec['sim_fd']))


if __name__ == '__main__':
    main()
