"""The scenario files' text: the bounded YAML reader (reader, on the parser's events: events)
and the writer of resolved scenarios (writer).
"""
