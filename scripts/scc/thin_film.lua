-- An axisymmetric thin film (lubrication) of a generalised Newtonian material on a plate: the
-- spread of a slump-flow deposit as the law alone gives it, without particles (docs/slump_flow.md,
-- "Beyond the bound"). With S = -dh/dr the surface slope, the shear stress at height z is
-- tau = rho g S (h - z) and the normal stress sigma_n = rho g (h - z) (hydrostatic), the velocity
-- u(z) = u_s + int_0^z gamma_dot(tau, sigma_n) dz' (u_s the slip at the base, a function of the
-- base stress), and the radial flux q = int_0^h u dz = u_s h + int_0^h (h - z) gamma_dot dz. Mass:
--   dh/dt = -(1/r) d(r q)/dr.
-- Cells of width dr from the axis (h the cell's mean height), fluxes at the faces from the face's
-- mean height and slope, backward Euler with the flux written as -D dh/dr, D = q / S from the last
-- iterate (Picard passes), one tridiagonal solve a pass: stable for the stiff slip and pre-yield
-- branches. Checked against the similarity solution of a Newtonian film (tests/lua/test_thin_film.lua).
--
--   local tf = require "scc.thin_film"
--   local film = tf.new{ dr = 0.005, h = { ... }, density = 2300, shear_rate = function(tau, sn) ... end,
--                        slip = function(tau_b) return 0 end }
--   film:advance(t)            -- to time t (s) from the film's time (0 at new)
--   film:front(h_min), film:rms_radius(), film:volume()
local M = {}

local Film = {}
Film.__index = Film

-- opts: dr (m), h (array of cell heights, m; cell k spans [(k-1) dr, k dr]), density (kg/m^3),
-- shear_rate(tau, sigma_n) -> 1/s (>= 0, 0 at tau = 0), slip(tau_b) -> m/s (nil: no slip), g (9.81),
-- quad (points of the z quadrature, 64), dt_max (s, 0.01), passes (Picard passes, 3).
function M.new(opts)
  for _, k in ipairs{ "dr", "h", "density", "shear_rate" } do
    if opts[k] == nil then error("thin_film.new: " .. k .. " is required", 2) end
  end
  local n = #opts.h
  if n < 3 then error("thin_film.new: h: expected at least 3 cells", 2) end
  local f = setmetatable({ dr = opts.dr, n = n, h = {}, rho = opts.density, g = opts.g or 9.81,
    rate = opts.shear_rate, slip = opts.slip, quad = opts.quad or 64, dt_max = opts.dt_max or 0.01,
    passes = opts.passes or 3, t = 0 }, Film)
  for k = 1, n do f.h[k] = opts.h[k] end
  for _ = 1, n do f.h[#f.h + 1] = 0 end  -- room to spread: twice the cells given
  f.n = #f.h
  return f
end

-- Flux (m^2/s, outward) through a face of height h with slope S = -dh/dr >= 0 (Simpson's rule in z).
function Film:flux(h, S)
  if h <= 0 or S <= 0 then return 0 end
  local rg = self.rho * self.g
  local m = self.quad
  local sum = 0
  for k = 0, m do
    local z = h * k / m
    local w = (k == 0 or k == m) and 1 or (k % 2 == 1 and 4 or 2)
    local d = h - z
    sum = sum + w * d * self.rate(rg * S * d, rg * d)
  end
  local q = sum * h / (3 * m)
  if self.slip then q = q + h * self.slip(rg * S * h) end
  return q
end

-- Face k between cells k and k+1, at r = k dr: its height, slope and D = q / S.
function Film:diffusivity(h)
  local D = {}
  for k = 1, self.n - 1 do
    local hf, S = 0.5 * (h[k] + h[k + 1]), (h[k] - h[k + 1]) / self.dr
    if S < 0 then S = -S end
    D[k] = S > 0 and self:flux(hf, S) / S or 0
  end
  return D
end

-- One backward-Euler step of dt: (h_k - h0_k) r_k dr = dt [r_{k+1/2} D (h_{k+1} - h_k) - r_{k-1/2} D (h_k - h_{k-1})] / dr
function Film:step(dt)
  local n, dr = self.n, self.dr
  local h0 = self.h
  local h = {}
  for k = 1, n do h[k] = h0[k] end
  for _ = 1, self.passes do
    local D = self:diffusivity(h)
    local a, b, c, d = {}, {}, {}, {}
    for k = 1, n do
      local rk = (k - 0.5) * dr
      local wl = k > 1 and (k - 1) * dr * D[k - 1] * dt / (dr * dr * rk) or 0
      local wr = k < n and k * dr * D[k] * dt / (dr * dr * rk) or 0
      a[k], b[k], c[k], d[k] = -wl, 1 + wl + wr, -wr, h0[k]
    end
    -- Thomas algorithm
    for k = 2, n do
      local m = a[k] / b[k - 1]
      b[k] = b[k] - m * c[k - 1]
      d[k] = d[k] - m * d[k - 1]
    end
    h[n] = d[n] / b[n]
    for k = n - 1, 1, -1 do h[k] = (d[k] - c[k] * h[k + 1]) / b[k] end
    for k = 1, n do if h[k] < 0 then h[k] = 0 end end
  end
  self.h = h
  self.t = self.t + dt
end

function Film:advance(t_end)
  while self.t < t_end - 1e-12 do self:step(math.min(self.dt_max, t_end - self.t)) end
end

function Film:volume()
  local v = 0
  for k = 1, self.n do v = v + 2 * math.pi * (k - 0.5) * self.dr * self.dr * self.h[k] end
  return v
end

-- sqrt(int r^2 h r dr / int h r dr)
function Film:rms_radius()
  local a, b = 0, 0
  for k = 1, self.n do
    local r = (k - 0.5) * self.dr
    a, b = a + r ^ 3 * self.h[k], b + r * self.h[k]
  end
  return math.sqrt(a / b)
end

-- The outer edge of the last cell at least h_min high (m).
function Film:front(h_min)
  for k = self.n, 1, -1 do
    if self.h[k] >= h_min then return k * self.dr end
  end
  return 0
end

return M
