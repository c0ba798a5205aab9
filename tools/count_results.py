"""Sum the JUnit XML files under a folder and print 'N passed, N failed, N skipped'.

Each rostest <test> node counts once: its rostest-*.xml summary already fails when any of the
node's test methods fail, so the per-method rosunit-*.xml copies are not counted again.
Exit status 1 when anything failed or nothing ran at all."""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def count(folder):
    passed = failed = skipped = 0
    for path in glob.glob(os.path.join(folder, '**', '*.xml'), recursive=True):
        if os.path.basename(path).startswith('rosunit-'):
            continue
        root = ET.parse(path).getroot()
        suites = [root] if root.tag == 'testsuite' else root.iter('testsuite')
        for suite in suites:
            tests = int(suite.get('tests', 0))
            bad = int(suite.get('failures', 0)) + int(suite.get('errors', 0))
            skip = int(suite.get('skipped', suite.get('skip', 0)) or 0)
            failed += bad
            skipped += skip
            passed += tests - bad - skip
    return passed, failed, skipped


if __name__ == '__main__':
    p, f, s = count(sys.argv[1])
    print('%d passed, %d failed, %d skipped' % (p, f, s))
    sys.exit(1 if f or not p else 0)
