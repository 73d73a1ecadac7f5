# A scene with a misspelt top-level key: `vantage validate` must reject it.
version: 1
rooms: {}
