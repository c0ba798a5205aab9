"""The package layout holds: no import cycles among lab4 modules, ROS runtime imports only in
lab4.nodes, every subpackage in setup.py, every test file beside its package's tests.

Imports are read with ast (module level and inside functions), nothing is imported. The checks are
run on made-up module trees first, so each is known to be able to fail."""
import ast
import os
import re

PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SRC = os.path.join(PKG_DIR, 'src')
TEST_DIR = os.path.join(PKG_DIR, 'test')
# Modules only node code may import: the ROS client runtime and the package's generated messages
# (which also need a catkin build).
NODE_ONLY = ('rospy', 'rospkg', 'rosgraph', 'tf2_ros', 'lab4.msg', 'lab4.srv')
NODES = 'lab4.nodes'


def module_files(src):
    """{module name: path} of every .py file under src/lab4 (a package is its __init__)."""
    modules = {}
    for folder, _, files in os.walk(os.path.join(src, 'lab4')):
        for name in files:
            if name.endswith('.py'):
                rel = os.path.relpath(os.path.join(folder, name), src)[:-3].split(os.sep)
                if rel[-1] == '__init__':
                    rel = rel[:-1]
                modules['.'.join(rel)] = os.path.join(folder, name)
    return modules


def imports(source, module, is_package=False):
    """Every name imported anywhere in `source` (module of that name): for `from a import b`
    both `a` and `a.b` (b may be a module or a name in a)."""
    names = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.extend(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = module.split('.')
                base = parts[:len(parts) - node.level + (1 if is_package else 0)]
                origin = '.'.join(base + ([node.module] if node.module else []))
            else:
                origin = node.module
            names.append(origin)
            names.extend('%s.%s' % (origin, a.name) for a in node.names)
    return names


def import_graph(modules):
    """{module: set of lab4 modules it imports}."""
    graph = {}
    for name, path in modules.items():
        edges = set()
        for imported in imports(open(path).read(), name, path.endswith('__init__.py')):
            if imported in modules and imported != name:
                edges.add(imported)
        graph[name] = edges
    return graph


def find_cycle(graph):
    """One import cycle as a list of modules (first == last), or None."""
    state = {}
    stack = []

    def visit(node):
        state[node] = 'open'
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 'open':
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                cycle = visit(nxt)
                if cycle:
                    return cycle
        stack.pop()
        state[node] = 'done'
        return None

    for node in sorted(graph):
        if node not in state:
            cycle = visit(node)
            if cycle:
                return cycle
    return None


def node_only_violations(modules):
    """(module, imported) for each ROS runtime or message import outside lab4.nodes."""
    found = []
    for name, path in sorted(modules.items()):
        if name == NODES or name.startswith(NODES + '.'):
            continue
        for imported in imports(open(path).read(), name, path.endswith('__init__.py')):
            if any(imported == n or imported.startswith(n + '.') for n in NODE_ONLY):
                found.append((name, imported))
    return found


def write_tree(root, files):
    for rel, text in files.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, 'w') as f:
            f.write(text)


def test_the_checks_find_a_cycle_and_a_rospy_import_in_a_made_up_tree(tmp_path):
    write_tree(str(tmp_path), {
        'lab4/__init__.py': '',
        'lab4/a/__init__.py': '',
        'lab4/a/one.py': 'from lab4.a import two\n',
        'lab4/a/two.py': 'def f():\n    from . import three\n',      # function level, relative
        'lab4/a/three.py': 'import lab4.a.one\n',
        'lab4/a/four.py': 'def g():\n    import rospy\n    from lab4.msg import Thing\n',
        'lab4/nodes/__init__.py': '',
        'lab4/nodes/node.py': 'import rospy\nfrom lab4.a.four import g\n',
    })
    modules = module_files(str(tmp_path))
    graph = import_graph(modules)
    assert graph['lab4.a.two'] == {'lab4.a', 'lab4.a.three'} and graph['lab4.nodes.node'] == {'lab4.a.four'}
    assert find_cycle(graph) == ['lab4.a.one', 'lab4.a.two', 'lab4.a.three', 'lab4.a.one']
    graph['lab4.a.three'] = set()
    assert find_cycle(graph) is None
    assert node_only_violations(modules) == [('lab4.a.four', 'rospy'), ('lab4.a.four', 'lab4.msg'),
                                             ('lab4.a.four', 'lab4.msg.Thing')]


def test_no_import_cycles_among_lab4_modules():
    modules = module_files(SRC)
    assert 'lab4.localization.grid_filter' in modules and 'lab4.nodes.task' in modules
    graph = import_graph(modules)
    assert 'lab4.localization.transformation' in graph['lab4.localization.bag_reader']
    cycle = find_cycle(graph)
    assert cycle is None, 'import cycle: %s' % ' -> '.join(cycle)


def test_ros_runtime_and_message_imports_only_in_lab4_nodes():
    modules = module_files(SRC)
    assert not node_only_violations(modules), node_only_violations(modules)
    # ... and the node code does use them, so the check looks at real imports.
    assert ('lab4.nodes.task', 'rospy') not in node_only_violations(modules)
    assert 'rospy' in imports(open(modules['lab4.nodes.task']).read(), 'lab4.nodes.task')


def test_every_subpackage_is_listed_in_setup_py():
    listed = set(re.findall(r"'(lab4(?:\.\w+)*)'", open(os.path.join(PKG_DIR, 'setup.py')).read()))
    packages = {name for name, path in module_files(SRC).items() if path.endswith('__init__.py')}
    assert packages >= {'lab4', 'lab4.common', 'lab4.localization', 'lab4.maze', 'lab4.tasks', 'lab4.nodes'}
    assert packages <= listed, 'not in setup.py packages: %s' % sorted(packages - listed)
    folders = {'lab4.' + d for d in os.listdir(os.path.join(SRC, 'lab4'))
               if os.path.isdir(os.path.join(SRC, 'lab4', d)) and d != '__pycache__'}
    assert folders <= packages, 'folders without __init__.py: %s' % sorted(folders - packages)


def misplaced_tests(test_dir, modules):
    """Test files not at test/<pkg>/test_<module>.py for a module src/lab4/<pkg>/<module>.py
    (test/tools/ for tools/*.py), and top-level test files named for a module of a subpackage."""
    subpackage_modules = {}
    for name in modules:
        parts = name.split('.')
        if len(parts) == 3:
            subpackage_modules.setdefault(parts[2], set()).add(parts[1])
    tools = {f[:-3] for f in os.listdir(os.path.join(PKG_DIR, 'tools')) if f.endswith('.py')}
    wrong = []
    for folder, dirs, files in os.walk(test_dir):
        dirs[:] = [d for d in dirs if d not in ('rostest', '__pycache__')]
        pkg = os.path.relpath(folder, test_dir)
        for f in files:
            if not (f.startswith('test_') and f.endswith('.py')):
                continue
            module = f[len('test_'):-3]
            if pkg == '.':
                ok = module not in subpackage_modules
            elif pkg == 'tools':
                ok = module in tools
            else:
                ok = 'lab4.%s.%s' % (pkg.replace(os.sep, '.'), module) in modules
            if not ok:
                wrong.append(os.path.relpath(os.path.join(folder, f), test_dir))
    return wrong


def test_misplaced_tests_are_found_in_a_made_up_test_tree(tmp_path):
    write_tree(str(tmp_path), {'maze/test_world.py': '', 'maze/test_grid.py': '',
                               'test_grid.py': '', 'test_docs.py': '', 'tools/test_nothing.py': '',
                               'rostest/test_ignored.py': ''})
    modules = module_files(SRC)
    assert sorted(misplaced_tests(str(tmp_path), modules)) == [
        'maze/test_grid.py', 'test_grid.py', 'tools/test_nothing.py']


def test_every_test_file_lives_under_the_test_dir_of_its_package():
    assert misplaced_tests(TEST_DIR, module_files(SRC)) == []
