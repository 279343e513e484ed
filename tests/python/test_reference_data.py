"""The stored reference runs (reference_data.py) are the runs their provenance names: the
current reference models with the current numpy and scipy, one file per run and none besides,
and the paper's point-mass run holds that model's samples."""

import numpy as np
import reference_data
import reference_point_mass as rpm


def test_every_stored_run_is_the_current_models():
    stale = [
        f"{run.path.name} ({run.call}): stored {run.stored_provenance()}"
        for run in reference_data.all_runs()
        if run.stored_provenance() != run.provenance()
    ]
    assert not stale, (
        f"reference runs missing or written by another reference model or numerics: {stale}; "
        f"write them anew: {reference_data.COMMAND}"
    )


def test_the_store_holds_no_file_of_another_run():
    kept = {run.path for run in reference_data.all_runs()}
    orphans = sorted(p.name for p in reference_data.STORE.glob("*.npz") if p not in kept)
    assert not orphans, f"{orphans} belong to no reference run; {reference_data.COMMAND} removes them"


def test_the_paper_run_holds_the_grid_and_its_start():
    """The 1 ms grid, finite samples, and at t = 0 the model's initial state: phi
    and both first segments' tensions of reference_point_mass's own start."""
    result = reference_data.PAPER_POINT_MASS.load()
    np.testing.assert_array_equal(result["t"], np.linspace(0.0, reference_data.T_END, reference_data.SAMPLES))
    assert all(np.all(np.isfinite(result[name])) for name in reference_data.SIGNALS)
    model = rpm.PointMassModel(rpm.Params())
    y0 = model.initial_state()
    assert result["phi"][0] == y0[4 * rpm.Params().n_masses]
    np.testing.assert_array_equal([result["F_v1"][0], result["F_v2"][0]], model.first_segment_tensions(0.0, y0))
