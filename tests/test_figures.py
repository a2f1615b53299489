"""Every figure says what it shows: each axis of the vehicle-track and study figures has a
label with a unit in brackets, the dipped-joint zoom draws the signal P2 is taken from,
the unfiltered peak and the moment the wheel reaches the joint, and no axis mixes units."""
import re

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from infinite_beam.vehicle_track.impact import low_passed  # noqa: E402
from infinite_beam.sweep import moving_load_figure, vehicle_track_figure  # noqa: E402
from infinite_beam.vehicle_track.case import Case  # noqa: E402
from infinite_beam.vehicle_track.plots import contact_force_figure, displacement_figure, snapshot_figure  # noqa: E402

UNIT = re.compile(r"\[[^\]]+\]")


def _axes_with_units(axs, twins=()):
    import matplotlib.pyplot as plt

    for ax in [*axs, *twins]:
        for label in (ax.get_ylabel(),) if ax in twins else (ax.get_xlabel(), ax.get_ylabel()):
            assert label and UNIT.search(label), (ax.get_title(), label)
    plt.close("all")


@pytest.fixture(scope="module")
def joint_run():
    # the bogie over a dipped joint on a short continuously supported section, coarse step
    cfg = Case({}).with_({"support.kind": "continuous", "run.dt": 1e-4, "run.ramp": 0.05, "run.settle": 0.02,
                          "section.element_size": 0.1, "section.margin": 3.0, "run.snapshots": 2})
    built, res = cfg.run()
    summary = cfg.metrics(built, res)
    summary["t_irregularity"] = built.t_irregularity
    return res, summary


def test_vehicle_track_figures_label_every_axis_with_its_unit(joint_run):
    res, summary = joint_run
    fig, axs = contact_force_figure(res, summary)
    zoom = axs[1]
    labels = [line.get_label() for line in zoom.get_lines()]
    assert any(lab.startswith("low-passed at 100 Hz") for lab in labels), labels
    assert any(lab.startswith("unfiltered peak") for lab in labels), labels
    assert "irregularity reached" in labels and any(lab.startswith("P1 =") for lab in labels)
    # the drawn low-passed line is the signal P2 is the maximum of
    low = next(ln for ln in zoom.get_lines() if ln.get_label().startswith("low-passed"))
    lead = summary["lead_wheel"]
    assert np.max(low.get_ydata()) * 1e3 == pytest.approx(
        np.max(low_passed(res.t, res.F[lead])[(res.t >= summary["t_irregularity"] - 0.005)
                                              & (res.t <= summary["t_irregularity"] + 0.03)]), rel=1e-12)
    assert np.max(low.get_ydata()) * 1e3 >= summary["P2"] * (1 - 1e-12)
    _axes_with_units(axs)
    fig, axs = displacement_figure(res)
    units = [UNIT.findall(ax.get_ylabel()) for ax in axs]
    assert all(len(u) == 1 for u in units), units  # one unit per axis: z_b, theta_b and compression apart
    twins = [a for a in fig.axes if a not in axs]
    assert twins and "[mrad]" in twins[0].get_ylabel()
    _axes_with_units(axs, twins)  # a twin axis shares its x label
    _axes_with_units(snapshot_figure(res)[1])


def test_study_figures_label_axes_and_legends_with_units():
    rows = [{"vehicle.speed": v, "support.k_p": k, "P1": 1.5e5 + v * 1e3, "P2": 1.2e5 + v * 5e2,
             "P2_jenkins": 1.1e5 + v * 5e2, "F_max": 0.0, "F_rms": 0.0} for v in (20.0, 40.0) for k in (1e8, 2e8)]
    fig, axs = vehicle_track_figure(rows, list(rows[0]))
    assert axs[0].get_xlabel() == "vehicle.speed [m/s]"
    legend = [line.get_label() for line in axs[0].get_lines()]
    assert all("N/m" in lab for lab in legend), legend
    _axes_with_units(axs)
    rows = [{"speed": v, "b": b, "w_steady": 1e-3, "error": 1e-4} for v in (10.0, 20.0) for b in (1e7, 4e7)]
    fig, axs = moving_load_figure(rows, list(rows[0]))
    assert all("N/m^2" in line.get_label() for line in axs[0].get_lines())
    _axes_with_units(axs)
