-- wrk: the same /solve body every time (after the first, every answer is a cache hit).
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = "{}"
