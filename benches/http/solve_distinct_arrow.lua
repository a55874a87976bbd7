-- wrk: a distinct /solve body on every request (foot_separation nudged by 1e-9 m each time), asked
-- for as an Arrow IPC stream, so every request is a cache miss, a real solve and an Arrow answer
-- (the trajectory's 201 × 22 float64, 44 kB).
local threads = {}
local counter = 0

function setup(thread)
  -- a global of the thread's own Lua state
  thread:set("id", #threads)
  table.insert(threads, thread)
end

function init(args)
  counter = 0
end

function request()
  counter = counter + 1
  local foot_separation = 0.8 + ((id or 0) * 100000000 + counter) * 1e-9
  local body = string.format('{"params":{"foot_separation":%.12f}}', foot_separation)
  return wrk.format("POST", "/solve", {
    ["Content-Type"] = "application/json",
    ["Accept"] = "application/vnd.apache.arrow.stream",
  }, body)
end

function done(summary, latency, requests)
  io.write(string.format("non-2xx or errors: %d\n",
    summary.errors.status + summary.errors.connect + summary.errors.read
      + summary.errors.write + summary.errors.timeout))
end
