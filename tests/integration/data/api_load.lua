-- wrk script for the daemon's load test: GETs over the read endpoints in turn, each connection
-- pausing 20 ms between requests (5 connections: at most 250 requests a second, a little over 200
-- with loopback latency on a busy 2-core machine), then one summary line the test parses.
local paths = {"/api/status", "/api/scans", "/api/plants", "/api/jobs", "/api/traits", "/api/schedules"}
local n = 0

request = function()
  n = n + 1
  return wrk.format("GET", paths[(n % #paths) + 1])
end

delay = function()
  return 20
end

done = function(summary, latency, requests)
  local e = summary.errors
  io.write(string.format("load: requests=%d duration_us=%d status_errors=%d socket_errors=%d p99_latency_us=%d\n",
    summary.requests, summary.duration, e.status, e.connect + e.read + e.write + e.timeout,
    latency:percentile(99)))
end
