"""Whole-roof planning (issue 14): roof files and meshes, the trade's layout, sorties.

``aeroroof roof plan`` lays out every shingle and nail of a roof (:mod:`aeroroof.roof.layout`),
splits the nails into sorties by battery and magazine (:mod:`aeroroof.roof.sorties`) and writes
one sortie file per flight (:mod:`aeroroof.roof.sortie_file`). ``aeroroof simulate``,
``campaign`` and ``fly`` fly a sortie file as the mission (:mod:`aeroroof.config.targets`).
Heavy imports (shapely, trimesh, matplotlib) stay inside functions, so importing this package
is light.
"""
