"""The meshcat view of a run: a listener on the event stream that never drives the run.

`scene` draws (site, soil, believed and true objects, domains, the arm); `live` paces it to a
meshcat server as the run happens; `recorder` bakes it into one offline HTML animation;
`cli_options` gives the `rex run` options that switch them on.
"""
