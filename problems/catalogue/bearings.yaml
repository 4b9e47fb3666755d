# Miniature deep-groove ball bearings, open (unshielded) type: bore d, outer
# diameter D, width B [mm]. Choosing an entry for bounds.r3 sets r3 = D/2 (a
# part radius: the line wraps at D/2 + t/2) and loads.losses.bearing_bore_radius = d/2.
# Sources: ISO 15:2017 (rolling bearings, radial, boundary dimensions), diameter
# series 8 (68x) and 9 (69x), for the ISO designations; the MR series are the
# Minebea/NMB, NSK and EZO miniature catalogues' metric inch-free sizes (open
# type; a shielded ZZ bearing of the same bore and outer diameter is wider).
# The ISO and MR names overlap: 682 and MR52 are the same 2 x 5 x 1.5 size.
source: "ISO 15:2017 boundary dimensions (diameter series 8, 9); NMB/Minebea and NSK miniature ball bearing catalogues (MR series), open type"
entries:
  - {name: "681",  bore: 1.0, outer_diameter: 3.0, width: 1.0}
  - {name: "691",  bore: 1.0, outer_diameter: 4.0, width: 1.6}
  - {name: "681X", bore: 1.5, outer_diameter: 4.0, width: 1.2}
  - {name: "691X", bore: 1.5, outer_diameter: 5.0, width: 2.0}
  - {name: "682",  bore: 2.0, outer_diameter: 5.0, width: 1.5}
  - {name: "MR52", bore: 2.0, outer_diameter: 5.0, width: 1.5}
  - {name: "692",  bore: 2.0, outer_diameter: 6.0, width: 2.3}
  - {name: "MR62", bore: 2.0, outer_diameter: 6.0, width: 2.5}
  - {name: "682X", bore: 2.5, outer_diameter: 6.0, width: 1.8}
  - {name: "MR63", bore: 3.0, outer_diameter: 6.0, width: 2.0}
  - {name: "683",  bore: 3.0, outer_diameter: 7.0, width: 2.0}
  - {name: "MR74", bore: 4.0, outer_diameter: 7.0, width: 2.0}
  - {name: "MR83", bore: 3.0, outer_diameter: 8.0, width: 2.5}
  - {name: "MR85", bore: 5.0, outer_diameter: 8.0, width: 2.0}
