"""Sum the JUnit XML files under a folder and print 'N passed, N failed, N skipped'.

rostest writes two files per <test> node: rosunit-<test-name>.xml with the node's own test methods,
and rostest-*.xml, whose one test case only says whether the node ran (it passes even when every
method failed). So the test methods are counted from the rosunit files and the rostest files
count only when the node itself did not run or timed out. rosunit records a skipped method as
passed, so the checkers print a line starting 'SKIP ' when they skip, and each such line in a
rosunit file's captured output counts as skipped. pytest's file counts as it is.
Exit status 1 when anything failed or nothing ran at all."""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def suite_counts(root):
    """(tests, bad, skipped) summed over the testsuite elements of one parsed file."""
    suites = [root] if root.tag == 'testsuite' else list(root.iter('testsuite'))
    tests = bad = skipped = 0
    for suite in suites:
        tests += int(suite.get('tests', 0))
        bad += int(suite.get('failures', 0)) + int(suite.get('errors', 0))
        skipped += int(suite.get('skipped', suite.get('skip', 0)) or 0)
    return tests, bad, skipped


def skip_lines(root):
    out = ''.join(e.text or '' for e in root.iter('system-out'))
    return sum(1 for line in out.splitlines() if line.startswith('SKIP '))


def count(folder):
    passed = failed = skipped = 0
    for path in sorted(glob.glob(os.path.join(folder, '**', '*.xml'), recursive=True)):
        root = ET.parse(path).getroot()
        tests, bad, skip = suite_counts(root)
        failed += bad
        name = os.path.basename(path)
        if name.startswith('rostest-'):
            continue
        if name.startswith('rosunit-'):
            skip += skip_lines(root)
        skipped += skip
        passed += tests - bad - skip
    return passed, failed, skipped


if __name__ == '__main__':
    p, f, s = count(sys.argv[1])
    print('%d passed, %d failed, %d skipped' % (p, f, s))
    sys.exit(1 if f or not p else 0)
