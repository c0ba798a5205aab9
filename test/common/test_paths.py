import os

import pytest

from lab4.common.paths import PKG_DIR, make_parent_folder, package_path


def test_package_path_is_inside_the_package_folder():
    assert package_path('config', 'localize.yaml') == os.path.join(PKG_DIR, 'config', 'localize.yaml')
    assert os.path.isfile(package_path('config', 'localize.yaml'))


def test_make_parent_folder_creates_the_missing_folders(tmp_path):
    make_parent_folder(str(tmp_path / 'a' / 'b' / 'run.csv'))
    assert (tmp_path / 'a' / 'b').is_dir() and not (tmp_path / 'a' / 'b' / 'run.csv').exists()
    make_parent_folder(str(tmp_path / 'a' / 'b' / 'run.csv'))     # there already: nothing to do


@pytest.mark.parametrize('below', [('x.csv',), ('deeper', 'x.csv')])
def test_a_file_on_the_way_is_said_as_such(tmp_path, below):
    blocker = tmp_path / 'run.csv'
    blocker.write_text('stamp\n')
    with pytest.raises(NotADirectoryError) as info:
        make_parent_folder(str(blocker.joinpath(*below)))
    assert info.value.strerror == '%s is a file, not a folder' % blocker
    assert not (blocker.parent / 'deeper').exists()
