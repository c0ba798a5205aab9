#!/usr/bin/env python3
"""rostest: rviz with config/localize.rviz on a virtual X display draws the localization.

Starts Xvfb and rviz, screenshots the screen (ImageMagick `import -window root`) until the
display colours of the tags and both paths show up, and always stops rviz and Xvfb again.
Skips, saying why, when Xvfb, rviz or import is not installed.
"""
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import numpy as np
import rospkg
import rospy
import rostest

from localize_run import remove_run_files

# Colours in config/localize.rviz and the tag markers (RGB 0..255); drawn unlit, so exact.
COLOURS = {'tag cubes': (255, 140, 0), 'estimated path': (40, 140, 255),
           'odometry-only path': (230, 60, 60)}
MIN_PIXELS = 50


def start_xvfb(log):
    """Xvfb on a display number it picks itself (-displayfd: no race with other tests);
    returns (process, ':N'). -noreset: a screenshot taken before a slow rviz connects would
    otherwise be the last client to leave, and the server reset breaks rviz's connection."""
    xvfb = subprocess.Popen(['Xvfb', '-displayfd', '1', '-noreset', '-screen', '0',
                             '1280x1024x24', '-nolisten', 'tcp'], stdout=subprocess.PIPE, stderr=log)
    number = xvfb.stdout.readline().decode().strip()
    return xvfb, ':%s' % number if number.isdigit() else None


def colour_counts(png):
    """Pixels of each of COLOURS in a screenshot."""
    import matplotlib.image
    image = np.round(matplotlib.image.imread(png)[:, :, :3] * 255).astype(int)
    return {name: int(np.all(np.abs(image - rgb) <= 3, axis=2).sum())
            for name, rgb in COLOURS.items()}


def stop(process):
    if process is not None and process.poll() is None:
        process.terminate()
        try:
            process.wait(5)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


class TestLocalizeRviz(unittest.TestCase):

    def test_screenshot_shows_the_localization(self):
        missing = [tool for tool in ('Xvfb', 'rviz', 'import') if shutil.which(tool) is None]
        if missing:
            reason = ('not installed: %s (Debian packages xvfb, rviz, imagemagick)'
                      % ', '.join(missing))
            print('SKIP rviz screenshot test: ' + reason, flush=True)
            self.skipTest(reason)
        config = os.path.join(rospkg.RosPack().get_path('lab4'), 'config', 'localize.rviz')
        # A folder of its own: tests of other workspaces may run at the same time.
        folder = tempfile.mkdtemp(prefix='lab4_localize_rviz_')
        shot = os.path.join(folder, 'screenshot.png')
        log = open(os.path.join(folder, 'xvfb_rviz.log'), 'w')
        xvfb = rviz = None
        passed = False
        try:
            xvfb, display = start_xvfb(log)
            self.assertTrue(display, 'Xvfb did not start (see %s)' % log.name)
            env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE='1')
            rviz = subprocess.Popen(['rviz', '-d', config], env=env, stdout=log,
                                    stderr=subprocess.STDOUT)
            counts = {}
            deadline = time.time() + float(rospy.get_param('~wait', 45.0))
            while time.time() < deadline and rviz.poll() is None:
                time.sleep(1.0)
                # png24: a screen still all black or grey would otherwise be written as a
                # grayscale PNG, which reads back without colour channels.
                if subprocess.call(['import', '-window', 'root', 'png24:' + shot], env=env,
                                   stderr=subprocess.DEVNULL) == 0:
                    counts = colour_counts(shot)
                    if min(counts.values()) >= MIN_PIXELS:
                        break
            print('rviz screenshot %s: pixels %s' % (shot, counts), flush=True)
            self.assertIsNone(rviz.poll(), 'rviz exited with status %s (see %s)'
                              % (rviz.returncode, log.name))
            self.assertTrue(counts, 'no screenshot taken')
            for name, n in counts.items():
                self.assertGreaterEqual(n, MIN_PIXELS, '%s not drawn in %s' % (name, shot))
            passed = True
        finally:
            stop(rviz)
            stop(xvfb)
            log.close()
        # Kept only when the test failed: the screenshot and the log are what to look at then.
        if passed:
            shutil.rmtree(folder)

    @classmethod
    def tearDownClass(cls):
        # The run's files are this test's litter. The screenshot can be done before the bag is
        # (a busy machine), so wait for the PNG the node writes at the end first.
        output = rospy.get_param('/grid_localization/output', '')
        if output:
            png = os.path.splitext(output)[0] + '.png'
            deadline = time.time() + 60.0
            while not os.path.exists(png) and time.time() < deadline and not rospy.is_shutdown():
                time.sleep(0.2)
            remove_run_files(output)

if __name__ == '__main__':
    rospy.init_node('check_localize_rviz')
    rostest.rosrun('lab4', 'localize_rviz_screenshot', TestLocalizeRviz)
