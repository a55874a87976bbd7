-- wrk: cached /solve asking for gzip (the compressed form is made once and cached).
wrk.method="POST"
wrk.headers["Content-Type"]="application/json"
wrk.headers["Accept-Encoding"]="gzip"
wrk.body="{}"
