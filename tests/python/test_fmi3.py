"""The FMI 3.0 model descriptions (issue 15) through fmpy's validators.

- each committed modelDescription/fmi3/<Name>/modelDescription.xml, the one
  the FMI 3.0 FMU will carry (tests/model_descriptions.rs checks that it is
  the generated one), passes fmpy's XML schema check of FMI 3.0 and its
  semantic checks (fmpy.validation.validate_model_description);
- its arrays are the FMI 2.0 vectors: every FMI 2.0 variable `base[k]` has
  an FMI 3.0 array `base` of dimension 3 with the same causality,
  variability and unit, and the start values in element order.
"""

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMUS = sorted(p.parent.name for p in (ROOT / "modelDescription" / "fmi3").glob("*/modelDescription.xml"))


def test_every_fmu_has_an_fmi3_description():
    fmi2 = sorted(p.parent.name for p in (ROOT / "modelDescription").glob("*/modelDescription.xml"))
    assert FMUS == fmi2


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_model_description_is_valid(name):
    from fmpy.model_description import read_model_description
    from fmpy.validation import validate_model_description

    md = read_model_description(str(ROOT / "modelDescription" / "fmi3" / name / "modelDescription.xml"), validate=True)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is None
    assert validate_model_description(md) == []


@pytest.mark.parametrize("name", FMUS)
def test_fmi3_arrays_are_the_fmi2_vectors(name):
    from fmpy.model_description import read_model_description

    md2 = read_model_description(str(ROOT / "modelDescription" / name / "modelDescription.xml"))
    md3 = read_model_description(str(ROOT / "modelDescription" / "fmi3" / name / "modelDescription.xml"))
    by_name = {v.name: v for v in md3.modelVariables}
    assert by_name["time"].causality == "independent"
    kinds = {"Real": "Float64", "Integer": "Int32"}
    seen = set()
    for v in md2.modelVariables:
        base, _, k = v.name.partition("[")
        w = by_name[base]
        assert (w.causality, w.variability, w.unit) == (v.causality, v.variability, v.unit), v.name
        assert w.type == kinds[v.type], v.name
        if k:
            assert [int(d.start) for d in w.dimensions] == [3], v.name
            if v.start is not None:
                assert float(str(w.start).split()[int(k[:-1]) - 1]) == float(v.start), v.name
        else:
            assert not w.dimensions and str(w.start) == str(v.start), v.name
        seen.add(base)
    assert seen | {"time"} == set(by_name)
