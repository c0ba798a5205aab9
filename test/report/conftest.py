"""The report tests' fixture: ffmpeg, for the tests that write or decode MP4."""
import shutil

import pytest


@pytest.fixture(scope='session')
def ffmpeg():
    """The ffmpeg executable (with ffprobe beside it), else the test is skipped."""
    path = shutil.which('ffmpeg')
    if not path or not shutil.which('ffprobe'):
        pytest.skip('ffmpeg/ffprobe not installed (Debian package ffmpeg, tools/debian-packages.txt)')
    return path
