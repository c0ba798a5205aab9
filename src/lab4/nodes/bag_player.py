"""`rosbag play --clock` of a bag into grid_localization's live topics (localize.launch
source:=topics play:=true): started by the node once it listens, so one command shows the live
mode on a bag; the run ends once the player has exited and what it played has arrived."""
import subprocess
import time

from lab4.common.child_process import stop_group

# After the player exits, how long (s, wall) the messages it sent last get to arrive.
SETTLE = 2.0
# How long the player gets to stop on SIGINT before it is killed (s).
STOP_WAIT = 3.0


class BagPlayer(object):
    """Plays `topics` of `bag` at `rate`; `expected`: how many messages it holds on them."""

    def __init__(self, bag, rate, topics, expected):
        self.bag = bag
        self.rate = rate
        self.topics = list(topics)
        self.expected = expected
        self.process = None
        self.exited = None

    def command(self):
        # --wait-for-subscribers: nothing is sent before the node's subscriptions are connected;
        # -q: no progress line on the node's console.
        return (['rosbag', 'play', '--clock', '-q', '--wait-for-subscribers', '-r',
                 repr(float(self.rate)), self.bag, '--topics'] + self.topics)

    def start(self):
        """Start it, in a session of its own (lab4.common.child_process); OSError when rosbag
        cannot be run."""
        self.process = subprocess.Popen(self.command(), stdout=subprocess.DEVNULL,
                                        start_new_session=True)

    @property
    def returncode(self):
        return None if self.process is None else self.process.poll()

    def finished(self, received):
        """True once the player has exited and `received` messages have arrived of what it
        played (or SETTLE s have passed since: the rest was lost)."""
        if self.returncode is None:
            return False
        if self.exited is None:
            self.exited = time.monotonic()
        return received >= self.expected or time.monotonic() - self.exited > SETTLE

    def stop(self):
        """Stop what still runs of the player: rosbag's front end and the play process it
        starts (SIGINT, as Ctrl-C; then SIGKILL)."""
        if self.process is not None:
            stop_group(self.process, STOP_WAIT)
