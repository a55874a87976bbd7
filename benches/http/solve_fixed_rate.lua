-- wrk: cached /solve with a pause of `delay_ms` (first script argument, default 10) before each
-- request on each connection: C connections then offer about C * 1000 / delay_ms requests/s.
wrk.method = "POST"
wrk.headers["Content-Type"] = "application/json"
wrk.body = "{}"
local delay_ms = 10

function init(args)
  if args[1] ~= nil then
    delay_ms = tonumber(args[1])
  end
end

function delay()
  return delay_ms
end
