"""The public API exports the loads, yield and codesign stages (issue 15, item 7)."""


import optdesign as od
import optdesign.pipeline as pipeline


def test_loads_yield_and_codesign_are_the_pipeline_stages():
    import optdesign.loads.run  # noqa: F401  (binds the subpackage of the same name)

    assert od.loads is pipeline.loads
    assert od.yield_of is pipeline.yield_of
    assert od.codesign is pipeline.codesign
    assert {"loads", "yield_of", "codesign", "animate"} <= set(od.__all__)
