"""The scenario format's parts: number types and described fields, the pydantic sections,
groups and their expansion (resolve).
"""
