"""The documents are generated from the benchmark JSON, every JSON says
which commit made it, and nothing points outside the repository."""
import glob
import json
import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'benchmarks'))
DOCS = [os.path.join(ROOT, 'README.md')] + sorted(
    glob.glob(os.path.join(ROOT, 'docs', '*.md')))


def test_generated_documents_match_the_json():
    # what `python benchmarks/report.py` would write is what is committed
    import report
    for path, text in report.render().items():
        with open(path) as f:
            assert f.read() == text, '%s is stale: run python ' \
                'benchmarks/report.py' % os.path.relpath(path, ROOT)


def in_history(commit):
    return subprocess.run(['git', 'cat-file', '-e', commit + '^{commit}'],
                          cwd=ROOT, capture_output=True).returncode == 0


@pytest.mark.parametrize('path', sorted(glob.glob(
    os.path.join(ROOT, 'benchmarks', 'results', '*.json')) + glob.glob(
    os.path.join(ROOT, 'isph_bingham', 'data', 'fit_*.json'))),
    ids=os.path.basename)
def test_every_result_records_a_commit_of_this_repository(path):
    with open(path) as f:
        p = json.load(f).get('provenance') or {}
    assert p.get('commit'), 'no provenance: rerun its benchmark'
    assert p.get('command') and p.get('machine')
    if subprocess.run(['git', 'rev-parse'], cwd=ROOT,
                      capture_output=True).returncode != 0:
        pytest.skip('not a git checkout')
    assert in_history(p['commit']), p['commit']


@pytest.mark.parametrize('path', DOCS, ids=os.path.basename)
def test_no_document_refers_to_files_outside_the_repository(path):
    with open(path) as f:
        text = f.read()
    for bad in ('SPEC.md', 'shared/', 'seed/', '../'):
        assert bad not in text, (bad, os.path.relpath(path, ROOT))
    for link in re.findall(r'\]\(([^)#]+)\)', text):
        if '://' in link:
            continue
        target = os.path.normpath(os.path.join(os.path.dirname(path), link))
        assert os.path.exists(target), link


def test_a_benchmark_runs_the_code_of_the_tree_it_names(tmp_path):
    """common.code_of: a ``python -m`` subprocess started from this
    checkout runs the package of the tree it names (the baseline of a
    timing pair), not this checkout's, which its working directory would
    otherwise put first on the module path."""
    from common import code_of
    pkg = tmp_path / 'isph_bingham'
    pkg.mkdir()
    (pkg / '__init__.py').write_text('')
    (pkg / 'where.py').write_text('print(__file__)\n')
    code = code_of(str(tmp_path))
    p = subprocess.run([sys.executable, '-m', 'isph_bingham.where'],
                       capture_output=True, text=True, **code)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == str(pkg / 'where.py')
