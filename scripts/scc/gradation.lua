-- The fit of numerical CA counts to a real aggregate (reference paper, section 2.2 a-f): choose
-- how many numerical CA of each shape and size make up the aggregate so that
--   a) the total CA volume, b) the shape index SI, c) the fineness modulus FM, and
--   d-f) the volume (= mass) fractions 5-10, 10-20 and over 20 mm
-- match the measured ones. docs/aggregates.md describes the choices; in short:
--   - a numerical CA's sieve size is its short axis d (the breadth, scc.geometry.aggregate_metrics):
--     it passes an opening D when d <= D, is retained on every FM sieve with D < d;
--   - FM (JIS A 1102 sieves 80 ... 0.15 mm) = sum of the cumulative fractions retained / 100;
--   - the SI of a set is Eq. 1 on the set, 6 / (SS d_m), with SS = total surface / total volume and
--     d_m the volume-weighted harmonic mean of d (what Eq. 3 estimates from a sieve analysis). It
--     equals the surface-weighted mean of the particles' own SI_k = 6 V_k / (S_k d_k).
--   - the counts minimise J = w_v (dN/N)^2 + w_si dSI^2 + w_fm dFM^2 + w_f sum_j df_j^2 + mu sum_k s_k^2
--     (s_k the volume share of candidate k: the small mu term picks, among count sets that meet
--     the targets equally, the one that spreads the volume over the candidates), first continuous
--     (non-negative least squares on the linearised residuals, Lawson-Hanson), then in integers (local moves
--     on the exact J). A target that the candidates cannot reach shows as a residual, not hidden.
local M = {}

M.fm_sieves = { 80, 40, 20, 10, 5, 2.5, 1.2, 0.6, 0.3, 0.15 }  -- mm
M.classes = { { name = "5-10 mm", hi = 10 }, { name = "10-20 mm", hi = 20 }, { name = "over 20 mm", hi = math.huge } }
local TOL = 1e-9

-- Size class (1, 2, 3) of a sieve size d (m).
function M.class_of(d)
  local mm = d * 1000
  for j, c in ipairs(M.classes) do
    if mm <= c.hi * (1 + TOL) then return j end
  end
end

-- Number of FM sieves a particle of sieve size d (m) is retained on.
function M.fm_sieves_retained(d)
  local mm, n = d * 1000, 0
  for _, D in ipairs(M.fm_sieves) do
    if D * (1 + TOL) < mm then n = n + 1 end
  end
  return n
end

-- FM of a grading given as fractions of the three classes, taking each class at its upper sieve
-- (5-10 mm retained on 5 mm and finer, etc.): FM = 6 + f_2 + 2 f_3 for f_1 + f_2 + f_3 = 1.
function M.fineness_modulus(fractions)
  return 6 * fractions[1] + 7 * fractions[2] + 8 * fractions[3]
end

local function check_aggregate(a, where)
  if type(a) ~= "table" then error(where .. ": aggregate: expected a table (see aggregates.paper), got " .. type(a), 3) end
  for _, k in ipairs({ "shape_index", "fineness_modulus", "volume_fraction" }) do
    if type(a[k]) ~= "number" or not (a[k] > 0) then
      error(where .. ": aggregate." .. k .. ": expected > 0, got " .. tostring(a[k]), 3)
    end
  end
  local f = a.fractions
  if type(f) ~= "table" or #f ~= 3 then
    error(where .. ": aggregate.fractions: expected {5-10, 10-20, over 20 mm} volume fractions, got " .. tostring(f), 3)
  end
  local s = 0
  for j = 1, 3 do
    if type(f[j]) ~= "number" or f[j] < 0 then error(where .. ": aggregate.fractions[" .. j .. "]: expected >= 0, got " .. tostring(f[j]), 3) end
    s = s + f[j]
  end
  if math.abs(s - 1) > 1e-6 then error(where .. ": aggregate.fractions: expected a sum of 1, got " .. string.format("%.6g", s), 3) end
end

-- Candidate numerical CA: SI/DPMP from a shape library, one per shape and breadth n = 1 .. n_max
-- cells (nominal size n l0), duplicates (the same cluster from two shapes) kept once.
function M.shape_candidates(library, names, l0, max_size)
  local scc = require "scc"
  local out, seen = {}, {}
  local n_max = math.max(1, math.floor(max_size / l0 + 1e-9))
  for _, name in ipairs(names) do
    for n = 1, n_max do
      local cells = library:offsets(name, n * l0, l0)
      if cells then
        local sorted = {}
        for e, c in ipairs(cells) do sorted[e] = c[1] .. "," .. c[2] .. "," .. c[3] end
        table.sort(sorted)
        local key = table.concat(sorted, ";")
        if not seen[key] then
          seen[key] = name
          local m = scc.geometry.aggregate_metrics(cells, l0)
          out[#out + 1] = { shape = name, size = n * l0, cells = cells, eps = m.particles, volume = m.volume,
                            surface = m.surface, d = m.breadth, si = m.shape_index, metrics = m,
                            class = M.class_of(m.breadth), fm = M.fm_sieves_retained(m.breadth) }
        end
      end
    end
  end
  return out
end

-- Candidate DPMP CA: spherical envelopes of diameter D in `sizes` (m). The sieve size is D (the
-- CA stands for a particle of that size); SI is not controlled by DPMP and not fitted.
function M.dpmp_candidates(sizes, l0)
  local dpmp = require "scc.aggregates.dpmp"
  local out = {}
  for _, D in ipairs(sizes) do
    local n = dpmp.ep_count(D, l0)
    out[#out + 1] = { shape = "DPMP", size = D, eps = n, volume = n * l0 ^ 3, surface = 0 / 0, d = D, si = 0 / 0,
                      class = M.class_of(D), fm = M.fm_sieves_retained(D) }
  end
  return out
end

-- Sums of a count vector (for J and the report).
local function sums(cands, counts)
  local s = { eps = 0, ca = 0, surface = 0, siw = 0, fmv = 0, vol = 0, cls = { 0, 0, 0 }, ridge = 0 }
  for k, c in ipairs(cands) do
    local x = counts[k]
    s.ca = s.ca + x
    s.eps = s.eps + x * c.eps
    s.vol = s.vol + x * c.volume
    if c.surface == c.surface then
      s.surface = s.surface + x * c.surface
      s.siw = s.siw + x * 6 * c.volume / c.d
    end
    s.fmv = s.fmv + x * c.volume * c.fm
    s.cls[c.class] = s.cls[c.class] + x * c.volume
  end
  return s
end

local function measures(s)
  local v = s.vol > 0 and s.vol or 1
  return { eps = s.eps, ca = s.ca, volume = s.vol, shape_index = s.surface > 0 and s.siw / s.surface or 0 / 0,
           fineness_modulus = s.fmv / v, fractions = { s.cls[1] / v, s.cls[2] / v, s.cls[3] / v } }
end

-- Solves A^T A y = A^T b for the columns in `set` (Gaussian elimination, partial pivoting).
local function lsq(A, b, cols)
  local n = #cols
  local G, r = {}, {}
  for a = 1, n do
    G[a], r[a] = {}, 0
    for i = 1, #A do r[a] = r[a] + A[i][cols[a]] * b[i] end
    for c = 1, n do
      local v = 0
      for i = 1, #A do v = v + A[i][cols[a]] * A[i][cols[c]] end
      G[a][c] = v
    end
  end
  for c = 1, n do
    local piv = c
    for a = c + 1, n do if math.abs(G[a][c]) > math.abs(G[piv][c]) then piv = a end end
    G[c], G[piv], r[c], r[piv] = G[piv], G[c], r[piv], r[c]
    local d = G[c][c]
    if d == 0 then d = 1e-300 end
    for a = c + 1, n do
      local f = G[a][c] / d
      if f ~= 0 then
        for q = c, n do G[a][q] = G[a][q] - f * G[c][q] end
        r[a] = r[a] - f * r[c]
      end
    end
  end
  local y = {}
  for a = n, 1, -1 do
    local v = r[a]
    for q = a + 1, n do v = v - G[a][q] * y[q] end
    y[a] = v / (G[a][a] ~= 0 and G[a][a] or 1e-300)
  end
  return y
end

-- Non-negative least squares min |A x - b|, x >= 0 (Lawson and Hanson 1974, the active-set
-- method), with the columns scaled to unit norm first. A: array of rows of n numbers.
function M.nnls(A, b, n)
  local scale = {}
  for k = 1, n do
    local v = 0
    for i = 1, #A do v = v + A[i][k] ^ 2 end
    scale[k] = v > 0 and math.sqrt(v) or 1
  end
  local S = {}
  for i = 1, #A do
    S[i] = {}
    for k = 1, n do S[i][k] = A[i][k] / scale[k] end
  end
  local x, P = {}, {}
  for k = 1, n do x[k] = 0 end
  local function gradient()
    local res, w = {}, {}
    for i = 1, #S do
      local v = b[i]
      for k = 1, n do v = v - S[i][k] * x[k] end
      res[i] = v
    end
    for k = 1, n do
      local v = 0
      for i = 1, #S do v = v + S[i][k] * res[i] end
      w[k] = v
    end
    return w
  end
  local tol = 1e-13
  for _ = 1, 3 * n + 10 do
    local w = gradient()
    local t, best = nil, tol
    for k = 1, n do if not P[k] and w[k] > best then t, best = k, w[k] end end
    if not t then break end
    P[t] = true
    for _ = 1, 3 * n + 10 do
      local cols = {}
      for k = 1, n do if P[k] then cols[#cols + 1] = k end end
      local y = lsq(S, b, cols)
      local z, ok = {}, true
      for k = 1, n do z[k] = 0 end
      for a, k in ipairs(cols) do
        z[k] = y[a]
        if y[a] <= 0 then ok = false end
      end
      if ok then x = z break end
      local alpha = math.huge
      for _, k in ipairs(cols) do
        if z[k] <= 0 then alpha = math.min(alpha, x[k] / (x[k] - z[k])) end
      end
      for k = 1, n do x[k] = x[k] + alpha * (z[k] - x[k]) end
      for _, k in ipairs(cols) do
        if x[k] <= 1e-15 then P[k] = nil; x[k] = 0 end
      end
    end
  end
  local out = {}
  for k = 1, n do out[k] = x[k] / scale[k] end
  return out
end

-- fit{aggregate =, l0 =, concrete_volume = (m^3) | ep_total =, method = "si_dpmp" | "dpmp",
--     library =, shapes = {names} (default aggregate.shapes or all), max_size = 0.04 (m),
--     dpmp_sizes = {m, ...}, weights = {volume =, shape_index =, fineness_modulus =, fractions =, spread =}}
function M.fit(def)
  local where = "gradation.fit"
  if type(def) ~= "table" then error(where .. ": expected a definition table, got " .. type(def), 2) end
  local allowed = { aggregate = 1, l0 = 1, concrete_volume = 1, ep_total = 1, method = 1, library = 1, shapes = 1,
                    max_size = 1, dpmp_sizes = 1, weights = 1 }
  for k in pairs(def) do
    if not allowed[k] then error(where .. ": unknown key '" .. tostring(k) .. "'", 2) end
  end
  local a = def.aggregate
  check_aggregate(a, where)
  local l0 = def.l0
  if type(l0) ~= "number" or not (l0 > 0) then error(where .. ": l0: expected > 0 (m), got " .. tostring(l0), 2) end
  local method = def.method or "si_dpmp"
  if method ~= "si_dpmp" and method ~= "dpmp" then
    error(where .. ": method: expected \"si_dpmp\" or \"dpmp\", got " .. tostring(method), 2)
  end
  local eps_t = def.ep_total
  if eps_t == nil then
    local vc = def.concrete_volume
    if type(vc) ~= "number" or not (vc > 0) then
      error(where .. ": concrete_volume: expected > 0 (m^3) or ep_total, got " .. tostring(vc), 2)
    end
    eps_t = math.floor(a.volume_fraction * vc / l0 ^ 3 + 0.5)
  end
  if math.type(eps_t) ~= "integer" or eps_t < 1 then error(where .. ": ep_total: expected an integer >= 1, got " .. tostring(eps_t), 2) end
  local w = { volume = 100, shape_index = 1, fineness_modulus = 1, fractions = 1, spread = 1e-4 }
  for k, v in pairs(def.weights or {}) do
    if w[k] == nil then error(where .. ": weights: unknown key '" .. tostring(k) .. "'", 2) end
    if type(v) ~= "number" or v < 0 then error(where .. ": weights." .. k .. ": expected >= 0, got " .. tostring(v), 2) end
    w[k] = v
  end
  local cands
  if method == "si_dpmp" then
    local lib = def.library or require "scc.aggregates.shapes"
    local names = def.shapes or a.shapes or lib:names()
    cands = M.shape_candidates(lib, names, l0, def.max_size or 0.04)
  else
    w.shape_index = 0
    cands = M.dpmp_candidates(def.dpmp_sizes or { 0.010, 0.015, 0.020, 0.025, 0.030 }, l0)
  end
  local K = #cands
  local V_t = eps_t * l0 ^ 3
  local f_t, si_t, fm_t = a.fractions, a.shape_index, a.fineness_modulus

  -- exact objective from sums
  local function J(s)
    local m = measures(s)
    local r = w.volume * ((s.eps - eps_t) / eps_t) ^ 2 + w.fineness_modulus * (m.fineness_modulus - fm_t) ^ 2
    if w.shape_index > 0 then r = r + w.shape_index * (m.shape_index - si_t) ^ 2 end
    for j = 1, 3 do r = r + w.fractions * (m.fractions[j] - f_t[j]) ^ 2 end
    return r + w.spread * s.ridge
  end

  -- continuous phase: rows of the linearised residuals, A c = b
  local function solve(S_ref)
    local rows, rhs = {}, {}
    local function row(scale, coef, target)
      local r = {}
      for k = 1, K do r[k] = math.sqrt(scale) * coef(cands[k]) end
      rows[#rows + 1], rhs[#rhs + 1] = r, math.sqrt(scale) * target
    end
    row(w.volume, function(c) return c.eps / eps_t end, 1)
    if w.shape_index > 0 then row(w.shape_index, function(c) return (6 * c.volume / c.d - si_t * c.surface) / S_ref end, 0) end
    row(w.fineness_modulus, function(c) return c.volume * (c.fm - fm_t) / V_t end, 0)
    for j = 1, 3 do row(w.fractions, function(c) return (c.class == j and c.volume or 0) / V_t end, f_t[j]) end
    -- the spread term as K more rows: sqrt(w_spread) s_k
    for k = 1, K do
      local r = {}
      for q = 1, K do r[q] = 0 end
      r[k] = math.sqrt(w.spread) * cands[k].volume / V_t
      rows[#rows + 1], rhs[#rhs + 1] = r, 0
    end
    return M.nnls(rows, rhs, K)
  end
  local x = solve(V_t * 4 / l0)
  do
    local s = sums(cands, x)
    if s.surface > 0 then x = solve(s.surface) end
  end

  -- integer phase: local moves on the exact J
  local counts = {}
  for k = 1, K do counts[k] = math.floor(x[k] + 0.5) end
  local s = sums(cands, counts)
  local function ridge_of(cnt)
    local r = 0
    for k = 1, K do r = r + (cnt[k] * cands[k].volume / V_t) ^ 2 end
    return r
  end
  s.ridge = ridge_of(counts)
  local function apply(st, k, dk)
    local c = cands[k]
    st.ca = st.ca + dk
    st.eps = st.eps + dk * c.eps
    st.vol = st.vol + dk * c.volume
    if c.surface == c.surface then
      st.surface = st.surface + dk * c.surface
      st.siw = st.siw + dk * 6 * c.volume / c.d
    end
    st.fmv = st.fmv + dk * c.volume * c.fm
    st.cls[c.class] = st.cls[c.class] + dk * c.volume
    local sh = c.volume / V_t
    st.ridge = st.ridge + ((counts[k] + dk) ^ 2 - counts[k] ^ 2) * sh * sh
  end
  local function copy(st)
    return { eps = st.eps, ca = st.ca, surface = st.surface, siw = st.siw, fmv = st.fmv, vol = st.vol,
             cls = { st.cls[1], st.cls[2], st.cls[3] }, ridge = st.ridge }
  end
  local best = J(s)
  local steps = { 100, 10, 1 }
  for _ = 1, 100000 do
    local improved = false
    for _, step in ipairs(steps) do
      for k = 1, K do
        for _, dk in ipairs({ step, -step }) do
          if counts[k] + dk >= 0 then
            local t = copy(s)
            apply(t, k, dk)
            local v = J(t)
            if v < best - 1e-15 then s, best, counts[k], improved = t, v, counts[k] + dk, true end
          end
        end
        for j = 1, K do
          if j ~= k and counts[j] >= step then
            local t = copy(s)
            apply(t, k, step)   -- apply reads counts[k] and counts[j] (for the spread term): j ~= k
            apply(t, j, -step)
            local v = J(t)
            if v < best - 1e-15 then
              s, best, improved = t, v, true
              counts[k], counts[j] = counts[k] + step, counts[j] - step
            end
          end
        end
      end
    end
    if not improved then break end
  end
  for k = 1, K do cands[k].count = counts[k] end
  local m = measures(s)
  return {
    method = method, l0 = l0, aggregate = a, weights = w, candidates = cands, objective = best,
    target = { eps = eps_t, volume = V_t, shape_index = si_t, fineness_modulus = fm_t,
               fractions = { f_t[1], f_t[2], f_t[3] } },
    achieved = m,
  }
end

-- The measures (eps, ca, volume, shape_index, fineness_modulus, fractions) of any set of
-- candidates with counts: counts[k] of cands[k].
function M.measure(cands, counts)
  return measures(sums(cands, counts))
end

-- Counts per shape name (Table 6 form).
function M.counts_by_shape(fit)
  local out = {}
  for _, c in ipairs(fit.candidates) do out[c.shape] = (out[c.shape] or 0) + c.count end
  return out
end

-- The report: target against achieved, Tables 5 and 6 beside the paper's (paper = {ca =, eps =,
-- mortar =, shapes = {LO = ...}}, optional), and the counts per shape and size. cells: the
-- concrete's lattice cells (for the mortar count). Returns the lines.
function M.report(fit, opts)
  opts = opts or {}
  local L = {}
  local function p(fmt, ...) L[#L + 1] = string.format(fmt, ...) end
  local t, m = fit.target, fit.achieved
  p("%-22s %10s %10s", "", "target", "achieved")
  p("%-22s %10d %10d", "EPs of CA", t.eps, m.eps)
  if fit.method == "si_dpmp" then p("%-22s %10.3f %10.3f", "shape index SI", t.shape_index, m.shape_index)
  else p("%-22s %10.3f %10s", "shape index SI", t.shape_index, "(not fitted)") end
  p("%-22s %10.3f %10.3f", "fineness modulus", t.fineness_modulus, m.fineness_modulus)
  for j, c in ipairs(M.classes) do
    p("%-22s %10.1f %10.1f", c.name .. " [%]", 100 * t.fractions[j], 100 * m.fractions[j])
  end
  local cells = opts.cells
  p("")
  p("Table 5 form      %12s %10s %16s", "CA particles", "EP of CA", "mortar particles")
  p("  this fit        %12d %10d %16s", m.ca, m.eps, cells and tostring(cells - m.eps) or "-")
  if opts.paper then
    p("  paper           %12d %10d %16d", opts.paper.ca, opts.paper.eps, opts.paper.mortar)
  end
  if fit.method == "si_dpmp" then
    local by = M.counts_by_shape(fit)
    local names = opts.names or {}
    if #names == 0 then
      local seen = {}
      for _, c in ipairs(fit.candidates) do if not seen[c.shape] then seen[c.shape] = true; names[#names + 1] = c.shape end end
    end
    local head, mine, theirs = "Table 6 form     ", "  this fit       ", "  paper          "
    for _, n in ipairs(names) do
      head = head .. string.format("%7s", n)
      mine = mine .. string.format("%7d", by[n] or 0)
      if opts.paper and opts.paper.shapes then theirs = theirs .. string.format("%7d", opts.paper.shapes[n] or 0) end
    end
    p("")
    p("%s", head)
    p("%s", mine)
    if opts.paper and opts.paper.shapes then p("%s", theirs) end
  end
  p("")
  p("%-6s %8s %9s %5s %7s %8s %7s", "shape", "size mm", "breadth", "EPs", "SI_k", "class", "count")
  for _, c in ipairs(fit.candidates) do
    p("%-6s %8.0f %9.1f %5d %7s %8s %7d", c.shape, c.size * 1000, c.d * 1000, c.eps,
      c.si == c.si and string.format("%.3f", c.si) or "-", M.classes[c.class].name:gsub(" mm", ""), c.count)
  end
  return L
end

return M
