import os

import numpy as np
import pytest
from PIL import Image

from lab4.report.video_file import FrameProgress, VideoError, VideoFile, choose_output, gif_palette, parse_size
from video_probe import decode, probe

W, H = 64, 48


def frames(n):
    """n distinct RGBA frames: a red square moving right over white."""
    out = []
    for k in range(n):
        a = np.full((H, W, 4), 255, np.uint8)
        a[10:20, 4 * k:4 * k + 10, :3] = (255, 0, 0)
        out.append(a.tobytes())
    return out


@pytest.mark.parametrize('at_total,expected', [
    (False, [(2, 25), (24, 25)]),               # 25 is in the same tenth (every 2) as 24
    (True, [(2, 25), (24, 25), (25, 25)])])
def test_frame_progress_tells_each_tenth_passed(at_total, expected):
    told = []
    written = FrameProgress(lambda done, total: told.append((done, total)), 25, at_total)
    assert [written.add(n) for n in (1, 1, 22, 1)] == [1, 2, 24, 25]
    assert told == expected
    assert FrameProgress(None, 25, at_total).add(25) == 25       # nobody to tell


def test_choose_output():
    assert choose_output(None, 'task1_video', '/usr/bin/ffmpeg') == ('task1_video.mp4', None)
    path, note = choose_output(None, 'task1_video', None)
    assert path == 'task1_video.gif' and 'ffmpeg not found' in note and 'GIF' in note
    assert choose_output('a/b.GIF', 'x', None) == ('a/b.GIF', None)
    with pytest.raises(VideoError, match='ffmpeg not found'):
        choose_output('out.mp4', 'x', None)
    with pytest.raises(VideoError, match='must end in .mp4'):
        choose_output('out.avi', 'x', '/usr/bin/ffmpeg')


@pytest.mark.parametrize('text,size', [('1280x720', (1280, 720)), ('640X360', (640, 360))])
def test_parse_size(text, size):
    assert parse_size(text) == size


@pytest.mark.parametrize('text', ['1280', '1281x720', '100x50', 'axb', '8000x4000'])
def test_parse_size_rejects(text):
    with pytest.raises(VideoError):
        parse_size(text)


def test_gif_frames_durations_and_colours(tmp_path):
    path = str(tmp_path / 'v.gif')
    video = VideoFile(path, (W, H), 15.0)
    pictures = frames(6)
    for f in pictures:
        video.write(f)
    video.write(pictures[-1], repeat=9)     # a pause: one GIF frame shown longer
    assert video.close() == os.path.getsize(path)
    assert video.frames == 15
    assert not [f for f in os.listdir(str(tmp_path)) if f != 'v.gif']    # the temporary is gone
    gif = Image.open(path)
    durations, images = [], []
    try:
        while True:
            durations.append(gif.info['duration'])
            images.append(np.asarray(gif.convert('RGB')))
            gif.seek(gif.tell() + 1)
    except EOFError:
        pass
    assert len(images) == 6
    assert sum(durations) == 1000       # 15 frames at 15 fps, exactly, in 1/100 s steps
    assert durations[-1] >= 9 * 60
    # Pure colours are in the palette: the frames come back exact.
    for k in (0, 3, 5):
        expected = np.frombuffer(pictures[k], np.uint8).reshape(H, W, 4)[:, :, :3]
        assert np.array_equal(images[k], expected)


def test_palette_has_256_colours():
    assert len(gif_palette().getpalette()) == 768


def test_mp4_frames_and_size(tmp_path, ffmpeg):
    path = str(tmp_path / 'v.mp4')
    video = VideoFile(path, (W, H), 10.0, ffmpeg)
    for f in frames(8):
        video.write(f)
    video.write(frames(8)[-1], repeat=4)
    video.close()
    stream = probe(path)
    assert (stream['codec_name'], stream['width'], stream['height']) == ('h264', W, H)
    assert int(stream['nb_read_frames']) == 12 and stream['r_frame_rate'] == '10/1'
    decoded = decode(path, W, H)
    red = decoded[3, 12:18, 14:20].astype(int)
    assert (red[..., 0] > 200).all() and (red[..., 1] < 60).all()


def test_unwritable_output_is_a_video_error(tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('x')
    with pytest.raises(VideoError, match='cannot write'):
        VideoFile(str(blocker / 'v.gif'), (W, H), 10.0)


def test_abort_leaves_nothing(tmp_path, ffmpeg):
    video = VideoFile(str(tmp_path / 'v.mp4'), (W, H), 10.0, ffmpeg)
    video.write(frames(1)[0])
    video.abort()
    assert os.listdir(str(tmp_path)) == []


def test_mp4_without_ffmpeg_is_refused(tmp_path):
    with pytest.raises(VideoError, match='ffmpeg not found'):
        VideoFile(str(tmp_path / 'v.mp4'), (W, H), 10.0, None)
    assert os.listdir(str(tmp_path)) == []
