"""Recording a run: trajectories and events (recorder), sensors (sensor_recorder), every
column's unit and meaning (data_dictionary).
"""
