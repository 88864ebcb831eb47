"""The engineering reference loads for a case, as summary.json and the study report give them
beside a computed load: ISO 19906 crushing for every structure (the 2019 edition, with the
2010 edition's figures beside it under their own name), and for a structure with a
sloping (conical) face - the ring add-on - the full sloping-structure methods of ISO 19906
A.8.2.4.4 (Croasdale & Cammaert 1994) and Ralston / IEC 61400-3 (references/sloping.py).

How the ring is read as a cone (stated in the output): an upward-breaking cone of waterline
diameter = the ring's outer (knife-edge) diameter, angle = its upper face's, top diameter =
the column's (where the face meets it); flexural strength = the ice's failure stress in
tension (``ice.failure.max_principal_stress``, the study's criterion), the ice's modulus and
density, ``environment.water_density``, ice-structure friction ``structure.friction``; no
rubble pile (h_r = 0: the study's 13 m of level ice over 1 s builds none), ride-up of one
layer (h_ru = h) for Ralston. The lower face breaking ice downward is not covered by either
method.
"""
from __future__ import annotations

from ..errors import CaseError
from ..references import ISO_EDITION, iso19906_range
from ..references.sloping import iso19906_sloping, ralston_sloping


def sloping_references(case) -> dict | None:
    """{'iso19906': {...terms}, 'ralston': {...}, 'inputs': {...}} for a ring structure, else
    None; a method that does not apply to the geometry gives its reason as 'error'."""
    if getattr(case.structure.shape, "value", case.structure.shape) != "ring" \
            or case.case.dimension != 3:
        return None
    ring, ice, mat = case.structure.ring, case.ice, case.ice.material
    inputs = {"waterline_diameter": ring.outer_diameter, "cone_angle_deg": ring.upper_angle,
              "top_diameter": case.structure.diameter, "thickness": ice.thickness,
              "flexural_strength": ice.failure.max_principal_stress,
              "youngs_modulus": mat.youngs_modulus, "poisson_ratio": mat.poisson_ratio,
              "ice_density": mat.density, "water_density": case.environment.water_density,
              "friction": case.structure.friction, "rubble_height": 0.0,
              "ride_up_thickness": ice.thickness}
    out = {"inputs": inputs, "reading": "the ring as an upward-breaking cone (its upper face)"}
    try:
        out["iso19906"] = iso19906_sloping(
            ring.outer_diameter, ice.thickness, ice.failure.max_principal_stress,
            mat.youngs_modulus, ring.upper_angle, case.structure.friction, 0.0,
            ice_density=mat.density, water_density=case.environment.water_density,
            poisson_ratio=mat.poisson_ratio).as_dict()
    except ValueError as exc:
        out["iso19906"] = {"error": str(exc)}
    try:
        out["ralston"] = ralston_sloping(
            ring.outer_diameter, ice.thickness, ice.failure.max_principal_stress,
            ring.upper_angle, case.structure.friction, ice.thickness,
            min(case.structure.diameter, 0.999 * ring.outer_diameter),
            ice_density=mat.density, water_density=case.environment.water_density).as_dict()
    except ValueError as exc:
        out["ralston"] = {"error": str(exc)}
    return out


def structure_width(case, structure=None) -> tuple[float, float]:
    """(width, height) of the structure as the ice meets it (geometry.shapes.loaded_width:
    the largest extent across the drift of its sections through the ice's thickness), from
    the structure that runs (``structure.geometry``) or, without one, built from the case;
    in 2D the wall's width, structure.diameter, at the waterline."""
    if case.case.dimension != 3:
        return float(case.structure.diameter), 0.0
    from ..geometry.shapes import build_structure, loaded_width
    from ..model.builder import ice_bottom
    geometry = getattr(structure, "geometry", None) or build_structure(case.structure)
    z0 = ice_bottom(case)
    return loaded_width(geometry, z0, z0 + case.ice.thickness, case.relative_drift)


def crushing_references(case, edition: str = ISO_EDITION, width: float | None = None) -> dict:
    """ISO 19906 global crushing of one edition for the structure's width (``width``, else
    structure_width of the case) and the ice, keyed by the regional C_R (3D only; {} in 2D
    or where no part of the structure lies in the ice). The formula is for vertical faces:
    beside a sloping structure (a cone, the ring) it is the crushing bound, not the load."""
    if case.case.dimension != 3:
        return {}
    w = structure_width(case)[0] if width is None else width
    return iso19906_range(w, case.ice.thickness, edition) if w > 0.0 else {}


def crushing_summary(case, width: tuple[float, float] | None = None) -> dict:
    """summary.json's reference fields: ``structure_width`` and ``structure_width_level``
    (what they are computed for), ``iso19906_crushing`` (the edition named by
    ``iso19906_edition``, 2019), ``iso19906_crushing_2010`` beside it."""
    w, z = width if width is not None else structure_width(case)
    return {"structure_width": w, "structure_width_level": z,
            "iso19906_crushing": crushing_references(case, width=w),
            "iso19906_crushing_2010": crushing_references(case, "2010", width=w),
            "iso19906_edition": ISO_EDITION}


# waterline widths (m) a mesh structure may have without --force: from a pile or a
# navigation mark to the widest gravity-based platforms (Hibernia, about 105 m); a mesh far
# outside is almost surely in the wrong unit or scale
MESH_WIDTH_RANGE = (0.05, 200.0)


def check_mesh_width(case) -> None:
    """A mesh structure whose width as the ice meets it (structure_width) is
    outside MESH_WIDTH_RANGE is refused (CaseError) unless the run is forced."""
    if case.structure.shape.value != "mesh" or case.case.dimension != 3:
        return
    w, z = structure_width(case)
    lo, hi = MESH_WIDTH_RANGE
    if w > 0.0 and not lo <= w <= hi:        # 0: not in the ice at all (the builder says)
        raise CaseError(f"structure.mesh.file = {case.structure.mesh.file!r}: the mesh is "
                        f"{w:.4g} m wide where the ice meets it (z = {z:.3g} m, after "
                        f"structure.mesh.scale = {case.structure.mesh.scale:g}), outside the "
                        f"{lo:g}-{hi:g} m of structures ice loads; lengths are in metres (a "
                        "mesh drawn in millimetres needs scale = 0.001): check the scale, or "
                        "run it with --force")
