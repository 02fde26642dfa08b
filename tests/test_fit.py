"""The rheology fit: its inversion on a surrogate made from a known smooth
model (so the answer is known off the grid), the forward-run cache, and the
command line on the shipped surrogate."""
import json
import os
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

from isph_bingham import fit, forward
from isph_bingham.errors import InputError

TAU = [100.0, 125.0, 150.0, 175.0, 200.0, 250.0, 300.0, 400.0, 500.0]
ETA = [10.0, 20.0, 40.0, 80.0, 160.0]
RHO = 2300.0


def model(tau, eta, rho=RHO):
    """A smooth stand-in for the L-flow: the final value falls with tau_y
    and grows a little with inertia (small eta_p); the time to 500 mm grows
    with eta_p and diverges where the final value nears 500 mm. A function
    of tau / rho and eta / rho, like the flow."""
    a, b = tau * RHO / rho, eta * RHO / rho
    final = 0.69 - 0.18 * np.log(a / 100.0) + 0.01 * np.log(160.0 / b)
    t = 0.05 * b ** 0.8 / np.maximum(final - 0.5, 1e-3) ** 0.5
    return final, (t if final > 0.5 else None)


def synthetic():
    runs = []
    for a in TAU:
        for b in ETA:
            f, t = model(a, b)
            runs.append(dict(tau_y=a, eta_p=b, final=f, band=[f - 0.002, f],
                             time=t))
    return fit.Surrogate(dict(scene='l_flow', rho0=RHO, tau_y=TAU, eta_p=ETA,
                              runs=runs, provenance=dict(commit='test'),
                              facts=dict(limit=0.7, eta_p=50.0, rho0=RHO,
                                         area=0.05, offset=0.1)))


@pytest.mark.parametrize('tau,eta', [(137.0, 33.0), (188.0, 14.0),
                                     (113.0, 120.0)])
def test_both_recovered_off_grid(tau, eta):
    value, t = model(tau, eta)
    f = fit.Fit(synthetic(), value, 0.005, RHO, t, 0.1)
    est = f.solve()
    # linear interpolation in log parameters of a smooth model
    assert est['tau_y'] == pytest.approx(tau, rel=0.02)
    assert est['eta_p'] == pytest.approx(eta, rel=0.05)
    lo, hi = est['tau_y_interval']
    assert lo <= tau <= hi
    lo, hi = est['eta_p_interval']
    assert lo <= eta <= hi


def test_tau_alone_and_its_interval_over_eta():
    value, _ = model(260.0, 50.0)
    f = fit.Fit(synthetic(), value, 0.005, RHO, eta_p=50.0)
    est = f.solve()
    assert est['tau_y'] == pytest.approx(260.0, rel=0.01)
    assert est['eta_p'] is None
    lo, hi = est['tau_y_interval']
    # the interval spans eta_p 10-160 too: wider than the tolerance alone
    at_10, at_160 = f.tau_at(10.0), f.tau_at(160.0)
    assert lo <= min(at_10, at_160) and hi >= max(at_10, at_160)


def test_density_through_tau_over_rho():
    value, t = model(150.0, 40.0, rho=2000.0)
    est = fit.Fit(synthetic(), value, 0.005, 2000.0, t, 0.1).solve()
    assert est['tau_y'] == pytest.approx(150.0, rel=0.02)
    assert est['eta_p'] == pytest.approx(40.0, rel=0.05)


def test_bad_input_names_the_range():
    s = synthetic()
    with pytest.raises(InputError, match='longer than the channel'):
        fit.Fit(s, 0.75, 0.005, RHO)
    with pytest.raises(InputError, match="outside the model's range"):
        fit.Fit(s, 0.05, 0.005, RHO)
    with pytest.raises(InputError, match='a time must be positive'):
        fit.Fit(s, 0.6, 0.005, RHO, -1.0)
    with pytest.raises(InputError, match='never reaches'):
        fit.Fit(s, 0.45, 0.005, RHO, 2.0)
    with pytest.raises(InputError, match='impossible for eta_p in 10-160'):
        fit.Fit(s, 0.6, 0.005, RHO, 500.0).solve()


# the forward-run cache ---------------------------------------------------
RES = dict(scene='l_flow', l_flow_final=0.6, l_flow_final_band=[0.59, 0.6],
           time_to_500=3.0)
P = dict(tau_y=150.0, eta_p=50.0, rho0=2300.0)


def test_cache_keeps_runs(tmp_path):
    path = str(tmp_path / 'c.sqlite')
    forward.Cache(path).put('l_flow', P, RES)
    again = forward.Cache(path)
    assert again.get('l_flow', P) == RES
    assert again.get('l_flow', dict(P, tau_y=151.0)) is None
    assert again.get('slump_flow', P) is None


def test_changed_model_misses(tmp_path, monkeypatch):
    c = forward.Cache(str(tmp_path / 'c.sqlite'))
    c.put('l_flow', P, RES)
    monkeypatch.setattr(forward, '_fingerprint', ['another model'])
    assert c.get('l_flow', P) is None


def test_cache_hit_runs_nothing(tmp_path, monkeypatch):
    import isph_bingham.examples as ex
    c = forward.Cache(str(tmp_path / 'c.sqlite'))
    c.put('l_flow', P, RES)

    def no_run(*a, **k):
        raise AssertionError('ran a forward run the cache holds')
    monkeypatch.setattr(ex, 'run_in_subprocess', no_run)
    assert forward.run('l_flow', P, c) == RES
    assert forward.run_many('l_flow', [P, P], c) == [RES, RES]
    with pytest.raises(AssertionError):
        forward.run('l_flow', dict(P, tau_y=160.0), c)


@pytest.mark.parametrize('kind', ['garbage', 'foreign', 'schema'])
def test_foreign_or_corrupt_cache_is_ignored(tmp_path, capfd, kind):
    path = str(tmp_path / 'c.sqlite')
    if kind == 'garbage':
        with open(path, 'wb') as f:
            f.write(b'this is not a database' * 100)
    else:
        db = sqlite3.connect(path)
        if kind == 'foreign':
            db.execute('CREATE TABLE runs (key TEXT, results TEXT)')
        else:
            forward.Cache._create(db)
            db.execute("UPDATE meta SET value = '0' WHERE key = 'schema'")
        db.commit()
        db.close()
    before = open(path, 'rb').read()
    c = forward.Cache(path)
    assert 'warning: ignoring the forward-run cache' in capfd.readouterr().err
    assert c.get('l_flow', P) is None
    c.put('l_flow', P, RES)
    assert open(path, 'rb').read() == before


def test_corrupt_entry_is_not_trusted(tmp_path, capfd):
    path = str(tmp_path / 'c.sqlite')
    c = forward.Cache(path)
    c.put('l_flow', P, RES)
    with c.db:
        c.db.execute("UPDATE runs SET results = '{broken'")
    assert c.get('l_flow', P) is None
    assert 'corrupted entry' in capfd.readouterr().err
    with c.db:
        c.db.execute("UPDATE runs SET results = ?",
                     (json.dumps(dict(RES, scene='slump_flow')),))
    assert c.get('l_flow', P) is None


# the command line, on the shipped surrogate ------------------------------
def cli(*args, cwd=None):
    return subprocess.run([sys.executable, '-m', 'isph_bingham.cli', 'fit',
                           'l_flow']
                          + list(args), capture_output=True, text=True,
                          cwd=cwd)


shipped = pytest.mark.skipif(not os.path.exists(fit.data_path('l_flow')),
                             reason='no shipped surrogate')


@shipped
@pytest.mark.parametrize('args,message', [
    (['--l-flow-value', '0.8'], 'longer than the channel (0.7 m)'),
    (['--l-flow-value', '0.6', '--time-to-500', '-2'],
     'a time must be positive'),
    (['--l-flow-value', '0.6', '--time-to-500', '900'],
     'impossible for eta_p in'),
    (['--l-flow-value', '0.6', '--rho0', '-5'], 'must be positive'),
    ([], 'required: --l-flow-value'),
    (['--l-flow-value', 'abc'], 'invalid float value'),
])
def test_cli_bad_input_one_line(tmp_path, args, message):
    p = cli(*args, cwd=str(tmp_path))
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('error: ')
    assert message in lines[0]
    assert not (tmp_path / 'fit.json').exists()


@shipped
def test_cli_writes_json_and_png(tmp_path):
    p = cli('--l-flow-value', '0.58', '--time-to-500', '6', '--output',
            str(tmp_path / 'f.json'))
    assert p.returncode == 0, p.stderr
    out = json.load(open(tmp_path / 'f.json'))
    for k in ('tau_y', 'eta_p', 'tau_y_interval', 'eta_p_interval'):
        assert out[k] is not None
    assert out['tau_y_interval'][0] <= out['tau_y'] <= out['tau_y_interval'][1]
    assert (tmp_path / 'f.png').stat().st_size > 10000


def test_exact_takes_its_run_into_the_surface(monkeypatch):
    # the "forward model" ends 15 mm longer and takes 20 % longer than the
    # surrogate's runs: its one run pulls the surface towards it, as one
    # run among the grid's (not all the way), and rescales the time onto it
    def true(tau, eta):
        f, t = model(tau, eta)
        return f + 0.015, 1.2 * t

    def run(scene, params, cache=None, env=None):
        f, t = true(params['tau_y'], params['eta_p'])
        return dict(scene=scene, l_flow_final=f, l_flow_final_band=[f, f],
                    time_to_500=t)
    monkeypatch.setattr(forward, 'run', run)
    value, t = true(160.0, 30.0)
    f = fit.Fit(synthetic(), value, 0.002, RHO, t, 0.05)
    est = f.solve()
    p = (est['tau_y'], est['eta_p'])
    before = float(f.final(*p))
    out = fit.refine(f, est, None)
    after = float(f.final(*p))
    assert abs(after - out['final']) < 0.95 * abs(before - out['final'])
    assert abs(after - out['final']) > 0.5 * abs(before - out['final'])
    assert float(f.time(*p)) == pytest.approx(out['time'], rel=1e-9)
    assert f.s.scatter > 0


def test_scatter_about_the_surface_is_measured():
    # the smooth model plus a fixed +-10 mm pattern (no random numbers):
    # the surface goes through the model, the scatter is the pattern's
    s = synthetic()
    runs = s.data['runs']
    for k, r in enumerate(runs):
        r['final'] += 0.01 * (1 if k % 2 else -1)
        r['band'] = None
    noisy = fit.Surrogate(dict(s.data, runs=runs))
    assert noisy.scatter == pytest.approx(0.01, rel=0.15)
    assert float(noisy.final(150.0, 40.0, RHO)) == pytest.approx(
        model(150.0, 40.0)[0], abs=0.005)


@shipped
def test_shipped_surface_falls_with_tau_y():
    # the bracketing root find needs a monotone curve at every eta_p
    s = fit.Surrogate.load('l_flow')
    tau = np.exp(np.linspace(np.log(s.tau[0]), np.log(s.tau[-1]), 200))
    for eta in np.exp(np.linspace(np.log(s.eta[0]), np.log(s.eta[-1]), 9)):
        f = s.final(tau, eta, s.rho_ref)
        below = f < s.facts['limit']
        assert np.all(np.diff(f[below]) < 0)


@pytest.mark.parametrize('model,warns', [('this', False), ('other', True),
                                         (None, True)])
def test_surrogate_of_another_model_warns(monkeypatch, capfd, model, warns):
    """A fit on a surrogate made by another version of the model (another
    fingerprint, or none recorded) says so; one made by this version does
    not."""
    data = json.load(open(fit.data_path('l_flow')))
    data.pop('model', None)
    if model is not None:
        data['model'] = forward.model_fingerprint() if model == 'this' \
            else 'another'
    monkeypatch.setattr(fit.Surrogate, 'load',
                        classmethod(lambda cls, scene: cls(data)))
    out, _ = fit.fit('l_flow', 0.56)
    err = capfd.readouterr().err
    assert out['surrogate']['made_by_this_model'] is (not warns)
    assert ('made by another version of the model' in err) is warns


def test_every_interval_holds_its_estimate():
    """On the shipped surrogate (not smooth: its grid values scatter), over
    measurements across its range, with and without a time, each interval
    contains the estimate it belongs to."""
    s = fit.Surrogate.load('l_flow')
    outside = []
    for value in np.linspace(0.45, 0.68, 24):
        for t in (None, 1.0, 3.0, 7.7, 12.0):
            try:
                est = fit.Fit(s, value, 0.005, RHO, t, 0.1).solve()
            except InputError:
                continue        # outside the model's range: no estimate
            for key in ('tau_y', 'eta_p'):
                if est[key] is None:
                    continue
                lo, hi = est[key + '_interval']
                if not lo <= est[key] <= hi:
                    outside.append((value, t, key, est[key], lo, hi))
    assert not outside
