"""The stored point-mass reference run (reference_data.py) is the run its
provenance names: the current reference_point_mass.py with the current numpy
and scipy, and it holds that model's samples."""

import numpy as np
import reference_data
import reference_point_mass as rpm


def test_the_stored_reference_run_is_the_current_models():
    stored = reference_data.stored_provenance()
    assert stored == reference_data.provenance(), (
        f"{reference_data.DATA} was written by another reference model or numerics "
        f"(stored: {stored}); write it anew: {reference_data.COMMAND}"
    )


def test_the_stored_run_holds_the_grid_and_its_start():
    """The 1 ms grid, finite samples, and at t = 0 the model's initial state: phi
    and both first segments' tensions of reference_point_mass's own start."""
    result = reference_data.load()
    np.testing.assert_array_equal(result.t, np.linspace(0.0, reference_data.T_END, reference_data.SAMPLES))
    assert all(np.all(np.isfinite(getattr(result, name))) for name in reference_data.SIGNALS)
    model = rpm.PointMassModel(rpm.Params())
    y0 = model.initial_state()
    assert result.phi[0] == y0[4 * rpm.Params().n_masses]
    np.testing.assert_array_equal([result.F_v1[0], result.F_v2[0]], model.first_segment_tensions(0.0, y0))
