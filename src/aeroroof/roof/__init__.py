"""Whole-roof planning (issue 14): roof files and meshes, the trade's layout, sorties.

``aeroroof roof plan`` lays out every shingle and nail of a roof (:mod:`aeroroof.roof.layout`),
splits the nails into sorties by battery and magazine (:mod:`aeroroof.roof.sorties`) and writes
one sortie file per flight (:mod:`aeroroof.roof.sortie_file`). ``aeroroof simulate`` does not
fly the sortie files yet (issue 14, item 5). Heavy imports (shapely, trimesh, matplotlib) stay
inside functions, so importing this package is light.
"""
