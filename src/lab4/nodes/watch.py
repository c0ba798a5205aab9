"""Whether another ROS node runs: the master knows it and its XML-RPC API answers.

grid_localization lingers after its bag only while the rviz started with it runs. A node that
crashed (rviz aborting without a display) stays registered with the master, so its API must
answer too; rosnode's ping would also change the process-wide socket timeout, hence this.
"""
import time
import xmlrpc.client

import rosgraph
import rospy

# A node whose process is stopped rather than dead must not hang the caller.
ANSWER_TIMEOUT = 3.0


class _TimeoutTransport(xmlrpc.client.Transport):

    def make_connection(self, host):
        connection = super(_TimeoutTransport, self).make_connection(host)
        connection.timeout = ANSWER_TIMEOUT
        return connection


def node_pid(name):
    """The process id of node `name` (a resolved name) by its getPid, or None when the master does
    not know it or it does not answer."""
    caller = rospy.get_name()
    try:
        uri = rosgraph.Master(caller).lookupNode(name)
        code, _, pid = xmlrpc.client.ServerProxy(uri, transport=_TimeoutTransport()).getPid(caller)
    except (rosgraph.MasterException, OSError, xmlrpc.client.Error):
        return None
    return pid if code == 1 else None


def node_answers(name):
    """True if the master knows node `name` (a resolved name) and the node answers getPid."""
    return node_pid(name) is not None


def wait_while_running(name, grace, since, period=1.0, answers=node_answers):
    """Block while node `name` answers. Until it first answers it may take until `grace` s
    after `since` (a time.monotonic() stamp) to come up. True once it is not running (it never
    came up, or went away), False if this node is shut down first."""
    seen = False
    while not rospy.is_shutdown():
        if answers(name):
            seen = True
        elif seen or time.monotonic() >= since + grace:
            return True
        time.sleep(period)
    return False
