"""Vessel files (config/vessels/*.yaml) read with ruamel.yaml (a dependency of rosbags),
so that tests take thruster positions and mass properties from the same file the node
reads, and compute what the physics says independently of the Rust code."""

import pathlib

import numpy as np
from ruamel.yaml import YAML

REPO = pathlib.Path(__file__).resolve().parents[2]


def load(name):
    return YAML(typ="safe").load((REPO / "config" / "vessels" / f"{name}.yaml").read_text())


def thrusters(name):
    return load(name)["thrusters"]


def skew(a):
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def mass_matrix(name):
    """M = M_RB + M_A about CO in BODY (FRD), physics.md eq. (3)."""
    v = load(name)
    rb = v["rigid_body"]
    m = rb["mass_kg"]
    rg = np.array(rb["cg_m"], dtype=float)
    inertia = np.array(rb["inertia_kg_m2"], dtype=float)
    if rb.get("inertia_about", "cg") == "cg":
        inertia = inertia - m * skew(rg) @ skew(rg)
    m_rb = np.zeros((6, 6))
    m_rb[:3, :3] = m * np.eye(3)
    m_rb[:3, 3:] = -m * skew(rg)
    m_rb[3:, :3] = m * skew(rg)
    m_rb[3:, 3:] = inertia
    am = v["added_mass"]
    m_a = np.diag(am["diagonal"]) if "diagonal" in am else np.array(am["matrix"], dtype=float)
    return m_rb + m_a
