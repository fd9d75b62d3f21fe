"""The interactive lighting lab (``pygl-lighting lab``): a scene in a window with a panel to tune it,
light gizmos, and the error of each frame against the oracle. ``state``, ``edits``, ``gizmos``,
``layout``, ``heatmap``, ``budget_view``, ``oracle_job`` and ``scene_watch`` hold no GL and no
window; ``panel`` and ``window`` map the user's input to them."""
