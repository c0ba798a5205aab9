"""Reading a produced video back: ffprobe's figures and the decoded frames."""
import json
import subprocess

import numpy as np


def probe(path):
    """ffprobe's view of the first video stream: codec, width, height and the frames it decodes."""
    out = subprocess.run(['ffprobe', '-v', 'error', '-count_frames', '-select_streams', 'v:0',
                          '-show_entries', 'stream=codec_name,width,height,nb_read_frames,r_frame_rate',
                          '-of', 'json', path], check=True, capture_output=True, text=True).stdout
    return json.loads(out)['streams'][0]


def decode(path, width, height):
    """Every frame of the video as (n, height, width, 3) uint8, decoded by ffmpeg."""
    raw = subprocess.run(['ffmpeg', '-v', 'error', '-i', path, '-f', 'rawvideo', '-pix_fmt', 'rgb24', '-'],
                         check=True, capture_output=True).stdout
    return np.frombuffer(raw, np.uint8).reshape(-1, height, width, 3)
