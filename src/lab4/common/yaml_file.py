"""A YAML file the user names (a parameter file, a rubric), read with one-line errors."""
import os

from lab4.common.command_files import file_problem


class YamlFileError(ValueError):
    """A YAML file that cannot be read; the message is one line naming it."""


def read_yaml(path, what):
    """What the YAML file `path` holds; YamlFileError, naming the file as `what` ('parameter
    file', '--rubric'), when it is not a regular file (a FIFO would block), cannot be read or is
    not YAML."""
    import yaml
    problem = file_problem(path) if os.path.exists(path) else None   # missing: open() says so
    if problem:
        raise YamlFileError('%s %s %s' % (what, path, problem))
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as err:
        raise YamlFileError('cannot read %s %s: %s' % (what, path, err.strerror or err))
    except yaml.YAMLError as err:
        raise YamlFileError('%s %s is not YAML: %s' % (what, path, str(err).splitlines()[0]))
