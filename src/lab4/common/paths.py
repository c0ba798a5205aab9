"""Where the package's own files are: the package folder holds config/ and data/ beside src/."""
import errno
import os

PKG_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def package_path(*parts):
    """A path inside the package folder, e.g. package_path('config', 'localize.yaml')."""
    return os.path.join(PKG_DIR, *parts)


def make_parent_folder(path):
    """Create the folder the file `path` goes in, with any missing parents (an output path names
    where the user wants the file). OSError with a one-line strerror, e.g. 'run.csv is a file,
    not a folder' when a part of the path is a file."""
    folder = os.path.dirname(os.path.abspath(path))
    existing = folder
    while not os.path.exists(existing):
        existing = os.path.dirname(existing)
    if not os.path.isdir(existing):
        raise NotADirectoryError(errno.ENOTDIR, '%s is a file, not a folder' % existing)
    os.makedirs(folder, exist_ok=True)
