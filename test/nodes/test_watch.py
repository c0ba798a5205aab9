"""src/lab4/nodes/watch.py against a stand-in master and node (XML-RPC servers in threads):
no ROS master needed."""
import socket
import threading
from xmlrpc.server import SimpleXMLRPCServer

import pytest
import rospy

from lab4.nodes import watch


def _serve(functions):
    server = SimpleXMLRPCServer(('127.0.0.1', 0), logRequests=False, allow_none=True)
    for name, function in functions.items():
        server.register_function(function, name)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, 'http://127.0.0.1:%d/' % server.server_address[1]


def _free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


@pytest.fixture
def master(monkeypatch):
    """A master whose registry is the dict it returns: node name -> XML-RPC URI."""
    registry = {}

    def lookup_node(caller, name):
        if name in registry:
            return [1, 'node api', registry[name]]
        return [-1, 'unknown node [%s]' % name, '']
    server, uri = _serve({'lookupNode': lookup_node})
    monkeypatch.setenv('ROS_MASTER_URI', uri)
    yield registry
    server.shutdown()
    server.server_close()


def test_a_node_answers_while_it_runs(master):
    node, uri = _serve({'getPid': lambda caller: [1, '', 4242]})
    master['/rviz'] = uri
    assert watch.node_answers('/rviz') and watch.node_pid('/rviz') == 4242
    assert not watch.node_answers('/other') and watch.node_pid('/other') is None     # never registered
    node.shutdown()
    node.server_close()
    # rviz aborted: still registered with the master, but nothing listens at its URI.
    assert not watch.node_answers('/rviz')
    master['/rviz'] = 'http://127.0.0.1:%d/' % _free_port()
    assert not watch.node_answers('/rviz')


def test_no_master_means_no_node(monkeypatch):
    monkeypatch.setenv('ROS_MASTER_URI', 'http://127.0.0.1:%d/' % _free_port())
    assert not watch.node_answers('/rviz')


def _answers(*replies):
    """A stand-in for node_answers: the given replies in turn, then False; and the calls."""
    calls = []

    def answers(name):
        calls.append(name)
        return replies[len(calls) - 1] if len(calls) <= len(replies) else False
    return answers, calls


def test_waits_while_the_node_runs_and_returns_when_it_goes():
    answers, calls = _answers(False, True, True, True)
    # A late start is fine within the grace; once seen, the first miss ends the wait.
    assert watch.wait_while_running('/rviz', 1e6, 0.0, period=0.0, answers=answers)
    assert calls == ['/rviz'] * 5


def test_a_node_that_never_comes_up_gets_the_grace_only():
    answers, calls = _answers()
    # The grace (0 s after `since` = now) is over: the first miss ends it.
    assert watch.wait_while_running('/rviz', 0.0, watch.time.monotonic(), period=0.0,
                                         answers=answers)
    assert len(calls) == 1
    # Within the grace it keeps asking, until the grace is over.
    answers, calls = _answers()
    assert watch.wait_while_running('/rviz', 0.05, watch.time.monotonic(),
                                         period=0.01, answers=answers)
    assert len(calls) > 1


def test_shutdown_ends_the_wait(monkeypatch):
    answers, calls = _answers(True, True, True)
    monkeypatch.setattr(rospy, 'is_shutdown', lambda: len(calls) >= 2)
    assert not watch.wait_while_running('/rviz', 0.0, 0.0, period=0.0, answers=answers)
