-- Probes that follow a cast (docs/casting.md), as probe columns for scene:run{ probes = ... } and
-- as readers of a run's probe series afterwards:
--   casting.levels(points)            fill level (scene:fill_level) at given points, one column each
--   casting.volumes()                 poured, in place and drained volume
--   casting.region(scene, region, o)  a region's unfilled volume and filled share (voids behind
--                                     bars or in corners), from its lattice points
--   casting.fill_time(result, col, v) the first probe time at which a column reached v
-- Volumes are m^3 (m^2 per metre of depth in 2D).
local M = {}

-- Columns {"level_<name>", fn}: the fill level (m, scene:fill_level: the concrete's top, not the
-- stream falling onto it) at each point {x =, y =, name =} (in 2D y is left out); NaN where no
-- concrete is yet. opts: radius, gap (m, default 1.5 l0 each).
function M.levels(points, opts)
  opts = opts or {}
  local cols = {}
  for k, p in ipairs(points) do
    local name = "level_" .. (p.name or tostring(k))
    cols[#cols + 1] = { name, function(s)
      return s:fill_level{ x = p.x, y = p.y, radius = opts.radius, gap = opts.gap }
    end }
  end
  return cols
end

-- Columns poured (by every inlet), in_place (fluid in the scene) and drained (by every outlet).
function M.volumes()
  return {
    { "poured", function(s) return s:casting().poured end },
    { "in_place", function(s) return s:casting().in_place end },
    { "drained", function(s) return s:casting().drained end },
  }
end

-- A region followed through the cast: its lattice points (scene:lattice_points, so points inside
-- bars or outside the formwork are not counted) are found once; probe:unfilled(scene) is the volume
-- of those with no concrete particle within `radius` (default 0.75 l0), probe:filled(scene) the
-- share that has one. opts: formwork, bars, exclude (as scene:lattice_points), radius, name.
function M.region(scene, region, opts)
  opts = opts or {}
  local lattice = { formwork = opts.formwork, bars = opts.bars, exclude = opts.exclude }
  local pts = scene:lattice_points(region, lattice)
  local dim = scene:dim()
  local n = #pts // dim
  if n == 0 then error("casting.region: the region holds no lattice point", 2) end
  local cell = scene:spacing() ^ dim
  local probe = { points = pts, count = n, volume = n * cell, name = opts.name or "region" }
  local at, empty
  local function count(s)
    if s:time() ~= at or not empty then at, empty = s:time(), s:unfilled(pts, { radius = opts.radius }) end
    return empty
  end
  function probe.unfilled(_, s) return count(s) * cell end
  function probe.filled(_, s) return 1 - count(s) / n end
  -- Columns "<name>_unfilled" (m^3) and "<name>_filled" (share).
  function probe.columns(self)
    return {
      { self.name .. "_unfilled", function(s) return self:unfilled(s) end },
      { self.name .. "_filled", function(s) return self:filled(s) end },
    }
  end
  return probe
end

-- The first time in a run's probe series (result.probes) at which column `col` reached `value`
-- (>=); nil if it never did. NaN rows are skipped.
function M.fill_time(result, col, value)
  local series = result.probes or error("casting.fill_time: the run has no probe series", 2)
  local v = series[col] or error("casting.fill_time: no probe column '" .. tostring(col) .. "'", 2)
  for i, x in ipairs(v) do
    if x == x and x >= value then return series.t[i] end
  end
  return nil
end

-- Concatenates lists of probe columns.
function M.columns(...)
  local out = {}
  for _, list in ipairs({ ... }) do
    for _, c in ipairs(list) do out[#out + 1] = c end
  end
  return out
end

return M
