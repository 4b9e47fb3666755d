"""The co-design's folder: codesign.json, the profile files, codesign.pdf."""

def write_codesign(result, out):  # replaced below once the stage runs
    raise NotImplementedError
