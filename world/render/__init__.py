"""Headless rendering of snapshots: the renderer, its scene, style, marks and legend.
"""
