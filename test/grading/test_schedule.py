"""The runs on a Dask cluster (lab4.grading.schedule): a local scheduler and two workers on
127.0.0.1 give the rows --jobs 1 gives, apart from wall_s."""
import csv
import os
import shutil
import subprocess
import time

import pytest

from grading_run import free_port
from lab4.common.paths import PKG_DIR, package_path
from lab4.grading.command import main

ARGS = ['--task', '1', '--starts', '7,13', '--max-time', '20', '--stall-limit', '4']


@pytest.fixture
def cluster(tmp_path):
    """tcp://127.0.0.1:PORT of a Dask scheduler with two one-thread workers, stopped after."""
    if not shutil.which('dask-scheduler'):
        pytest.skip('dask-scheduler not installed (Debian package python3-distributed)')
    port = free_port()
    address = 'tcp://127.0.0.1:%d' % port
    env = dict(os.environ, PYTHONPATH=os.path.join(PKG_DIR, 'src'))
    log = open(str(tmp_path / 'dask.log'), 'w')
    started = [subprocess.Popen(['dask-scheduler', '--host', '127.0.0.1', '--port', str(port), '--no-dashboard'],
                                stdout=log, stderr=log, env=env)]
    try:
        for _ in range(2):
            started.append(subprocess.Popen(['dask-worker', address, '--nthreads', '1', '--no-nanny', '--no-dashboard',
                                             '--host', '127.0.0.1'], stdout=log, stderr=log, env=env))
        from distributed import Client
        deadline = time.time() + 60
        while True:
            try:
                with Client(address, timeout=5) as client:
                    client.wait_for_workers(2, timeout=30)
                break
            except (OSError, TimeoutError):
                assert time.time() < deadline, open(str(tmp_path / 'dask.log')).read()[-2000:]
        yield address
    finally:
        for process in reversed(started):
            process.terminate()
        for process in started:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        log.close()


def rows(folder):
    with open(os.path.join(folder, 'runs.csv')) as f:
        return [{k: v for k, v in r.items() if k != 'wall_s'} for r in csv.DictReader(f)]


def test_the_cluster_gives_the_rows_of_jobs_1(cluster, tmp_path):
    submissions = tmp_path / 'class'
    submissions.mkdir()
    for name in ('ada', 'ben.py', 'dev.py'):
        source = package_path('examples', 'class', name)
        (shutil.copytree if os.path.isdir(source) else shutil.copy)(source, str(submissions / name))
    assert main([str(submissions), '--out', str(tmp_path / 'local'), '--jobs', '1'] + ARGS) == 0
    assert main([str(submissions), '--out', str(tmp_path / 'dask'), '--scheduler', cluster] + ARGS) == 0
    local = rows(str(tmp_path / 'local'))
    assert len(local) == 6 and {r['status'] for r in local} == {'ok'}
    assert rows(str(tmp_path / 'dask')) == local
