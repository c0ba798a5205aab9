"""Where the package's own files are: the package folder holds config/ and data/ beside src/."""
import os

PKG_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def package_path(*parts):
    """A path inside the package folder, e.g. package_path('config', 'localize.yaml')."""
    return os.path.join(PKG_DIR, *parts)
