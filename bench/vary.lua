-- wrk script: every request a different camera/seed, so the response cache never answers and
-- each request is a real render. Threads get disjoint seed ranges, runs disjoint ATELIER_SEED_BASEs.
local threads = {}
local next_id = 0

function setup(thread)
  thread:set("id", next_id)
  next_id = next_id + 1
  table.insert(threads, thread)
end

function init(args)
  n = (tonumber(os.getenv("ATELIER_SEED_BASE")) or 0) + id * 10000000
  base = os.getenv("ATELIER_QUERY") or "model=knot.obj&style=cel&width=512&height=512"
end

function request()
  n = n + 1
  return wrk.format("GET", "/api/v1/render?" .. base .. "&azimuth=" .. (n % 360) .. "&seed=" .. n)
end
