# The report of bench/rd_claim.sh (docs/results/rd_claim.md, in docs/RESULTS.md §4's format):
# reads the rd.csv files `salient rd` wrote, one per mesh (the mesh is the name of the file's
# folder), and prints Markdown. Variables: meshes (the coloured meshes, space-separated), heat
# (the scalar-field case's folder, or empty), qp, rates, heat_rates, seconds.
#
# rd.csv columns: 1 split, 2 rate_bpv, 3 bytes, 4 vertices, 5 faces, 6 hausdorff, 7 rms,
# 8 color_dE, 9 psnr, 10 ssim, 11 scalar_err, 12 reference_of, 13 dark_triangles.

# Lee, Lavoué, Dupont 2012 (MEPP2 "Compression Valence", 10-bit positions, colours), as quoted in
# issue 10 ("The best published progressive colour coder..."), measured there by an independent
# evaluator: vertices, ΔE, SSIM. Hausdorff is not quoted for these points.
function lee_table() {
  lee["swirl_colorgradient", 2] = "339 0.71 0.939"
  lee["swirl_colorgradient", 4] = "754 0.44 0.952"
  lee["swirl_colorgradient", 6] = "1383 0.38 0.954"
  lee["monkey2", 6] = "120 3.61 0.828"
  lee_order[1] = "swirl_colorgradient" SUBSEP 2
  lee_order[2] = "swirl_colorgradient" SUBSEP 4
  lee_order[3] = "swirl_colorgradient" SUBSEP 6
  lee_order[4] = "monkey2" SUBSEP 6
  lee_count = 4
}

function num(v, format) { return v == "" ? "–" : sprintf(format, v + 0) }
function pct(x) { return sprintf("%+.1f%%", 100 * x) }
function yes(b) { return b ? "yes" : "**no**" }
function k(m, s, r) { return m SUBSEP s SUBSEP r }

FNR == 1 {
  mesh = FILENAME
  sub(/\/rd\.csv$/, "", mesh)
  sub(/.*\//, "", mesh)
  next
}
{
  series = $1 == "simplified" ? "ref_" $12 : $1
  key = k(mesh, series, $2)
  V[key] = $4; H[key] = $6; DE[key] = $8; S[key] = $10; F[key] = $11; BYTES[key] = $3; D[key] = $13
}

END {
  lee_table()
  n_mesh = split(meshes, M, " ")
  n_rate = split(rates, R, ",")
  modes[1] = "middle"; modes[2] = "data"

  printf "`salient rd MESH --qp %s --split middle,data --drive color --rates %s` on %d coloured meshes", qp, rates, n_mesh
  if (heat != "") printf "; the heat field (`bench/heat_field` on horse.off) with `--drive scalar:temperature --rates %s`", heat_rates
  printf "; %d s in all (`bash bench/rd_claim.sh`). The reference (\"ref\") is the input simplified by `meshopt_simplify` to the vertex count of each level (a subset of its vertices with their own colours, at their cells' centres on the stream's --qp grid as the full decode places them), measured the same way.\n\n", seconds

  # --- the targets
  rises_mesh["middle"] = rises_mesh["data"] = 0
  for (i = 1; i <= n_mesh; i++)
    for (j = 1; j <= 2; j++) {
      ok = 1
      for (r = 2; r <= n_rate; r++)
        if (S[k(M[i], modes[j], R[r])] + 0 < S[k(M[i], modes[j], R[r - 1])] + 0) ok = 0
      rises[M[i], modes[j]] = ok
      rises_mesh[modes[j]] += ok
    }
  lower_de = higher_ssim = both = 0
  for (p = 1; p <= lee_count; p++) {
    split(lee_order[p], mr, SUBSEP)
    split(lee[mr[1], mr[2]], L, " ")
    kd = k(mr[1], "data", mr[2])
    if (!(kd in DE)) continue
    lee_points++
    a = DE[kd] + 0 < L[2] + 0; b = S[kd] + 0 > L[3] + 0
    lower_de += a; higher_ssim += b; both += a && b
  }
  cases = lower = 0; change_sum = 0; change_n = 0
  for (i = 1; i <= n_mesh; i++)
    for (r = 1; r <= n_rate; r++) {
      dm = DE[k(M[i], "middle", R[r])]; dd = DE[k(M[i], "data", R[r])]
      if (dm == "" || dd == "") continue
      cases++; lower += dd + 0 < dm + 0
      if (R[r] + 0 >= 2 && R[r] + 0 <= 4) { change_sum += (dd - dm) / dm; change_n++ }
    }
  levels = within = 0; gap_sum = 0; gap_max = -1
  for (i = 1; i <= n_mesh; i++)
    for (j = 1; j <= 2; j++)
      for (r = 1; r <= n_rate; r++) {
        s = S[k(M[i], modes[j], R[r])]; t = S[k(M[i], "ref_" modes[j], R[r])]
        if (s == "" || t == "") continue
        gap = t - s
        levels++; within += gap <= 0.02; gap_sum += gap
        if (gap > gap_max) { gap_max = gap; gap_where = M[i] " " modes[j] " @ " R[r] }
      }
  dark_levels = clean_levels = 0; dark["middle"] = dark["data"] = 0
  for (i = 1; i <= n_mesh; i++)
    for (j = 1; j <= 2; j++)
      for (r = 1; r <= n_rate; r++) {
        d = D[k(M[i], modes[j], R[r])]
        if (d == "") continue
        dark_levels++; clean_levels += d + 0 == 0; dark[modes[j]] += d
      }
  n_heat = split(heat_rates, HR, ",")
  heat_better = heat_rates_measured = 0
  for (r = 1; r <= n_heat && heat != ""; r++) {
    fm = F[k(heat, "middle", HR[r])]; fd = F[k(heat, "data", HR[r])]
    if (fm == "" || fd == "") continue
    heat_rates_measured++; heat_better += fd <= 0.85 * fm
  }

  print "| target (issue 10) | measured | met |"
  print "|---|---|---|"
  printf "| SSIM rises with the rate on every coloured mesh | middle: %d of %d meshes, data: %d of %d | %s |\n", \
    rises_mesh["middle"], n_mesh, rises_mesh["data"], n_mesh, yes(rises_mesh["middle"] == n_mesh && rises_mesh["data"] == n_mesh)
  printf "| against Lee 2012 (data): lower ΔE and higher SSIM at ≥ 75%% of the quoted points | ΔE lower at %d, SSIM higher at %d, both at %d of %d | %s |\n", \
    lower_de, higher_ssim, both, lee_points, yes(lee_points > 0 && both >= 0.75 * lee_points)
  printf "| at equal vertex count, SSIM within 0.02 of the reference | %d of %d levels; mean gap %.3f, largest %.3f (%s) | %s |\n", \
    within, levels, levels ? gap_sum / levels : 0, gap_max, gap_where, yes(levels > 0 && within == levels)
  printf "| data against middle: mean ΔE ≥ 15%% lower at 2–4 bpv | mean change %s over %d cases | %s |\n", \
    change_n ? pct(change_sum / change_n) : "–", change_n, yes(change_n > 0 && change_sum / change_n <= -0.15)
  printf "| data against middle: lower ΔE in ≥ 80%% of (mesh, rate) cases | %d of %d (%.0f%%) | %s |\n", \
    lower, cases, cases ? 100 * lower / cases : 0, yes(cases > 0 && lower >= 0.8 * cases)
  printf "| clean levels (item 4): no triangle wound against the surface around it (dark with smooth normals, culled as a back face) | %d of %d levels; %d such triangles with middle cuts, %d with data cuts | %s |\n", \
    clean_levels, dark_levels, dark["middle"], dark["data"], yes(dark_levels > 0 && clean_levels == dark_levels)
  if (heat != "")
    printf "| heat field: field error ≥ 15%% lower with `--drive scalar:temperature` at 3 of 4 rates | at %d of %d rates | %s |\n", \
      heat_better, heat_rates_measured, yes(heat_better >= 3)

  # --- SSIM against rate
  printf "\nSSIM against rate (the first target):\n\n| mesh | middle %s | rises | data %s | rises |\n|---|---|---|---|---|\n", rates, rates
  for (i = 1; i <= n_mesh; i++) {
    line = "| " M[i]
    for (j = 1; j <= 2; j++) {
      cell = ""
      for (r = 1; r <= n_rate; r++) cell = cell (r > 1 ? " / " : "") num(S[k(M[i], modes[j], R[r])], "%.3f")
      line = line " | " cell " | " yes(rises[M[i], modes[j]])
    }
    print line " |"
  }

  # --- Lee
  printf "\nAgainst Lee–Lavoué–Dupont 2012 (figures from issue 10; salient with data-driven cuts):\n\n"
  print "| mesh @ bpv | Lee: vertices / ΔE / SSIM | salient data: vertices / ΔE / SSIM / Hausdorff | ref at salient's count: ΔE / SSIM | ΔE lower | SSIM higher |"
  print "|---|---|---|---|---|---|"
  for (p = 1; p <= lee_count; p++) {
    split(lee_order[p], mr, SUBSEP)
    split(lee[mr[1], mr[2]], L, " ")
    kd = k(mr[1], "data", mr[2]); kr = k(mr[1], "ref_data", mr[2])
    if (!(kd in DE)) continue
    printf "| %s @ %s | %d / %.2f / %.3f | %d / %.2f / %.3f / %.4f | %s / %s | %s | %s |\n", mr[1], mr[2], L[1], L[2], L[3], \
      V[kd], DE[kd], S[kd], H[kd], num(DE[kr], "%.2f"), num(S[kr], "%.3f"), yes(DE[kd] + 0 < L[2] + 0), yes(S[kd] + 0 > L[3] + 0)
  }

  # --- per mesh
  for (i = 1; i <= n_mesh; i++) {
    printf "\n**%s** (`docs/results/%s/`):\n\n", M[i], M[i]
    print "| bpv | cut | vertices | Hausdorff | ΔE | SSIM | ref vertices | ref Hausdorff | ref ΔE | ref SSIM | SSIM gap |"
    print "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    for (r = 1; r <= n_rate; r++)
      for (j = 1; j <= 2; j++) {
        kl = k(M[i], modes[j], R[r]); kr = k(M[i], "ref_" modes[j], R[r])
        if (!(kl in V)) continue
        printf "| %s | %s | %d | %s | %s | %s | %s | %s | %s | %s | %s |\n", R[r], modes[j], V[kl], num(H[kl], "%.4f"), \
          num(DE[kl], "%.2f"), num(S[kl], "%.3f"), num(V[kr], "%d"), num(H[kr], "%.4f"), num(DE[kr], "%.2f"), \
          num(S[kr], "%.3f"), (kr in S && S[kr] != "" && S[kl] != "") ? sprintf("%.3f", S[kr] - S[kl]) : "–"
      }
  }

  # --- the heat field
  if (heat != "") {
    printf "\n**%s**: field error (mean |ΔT| at closest points over the range of T) per rate:\n\n", heat
    print "| bpv | vertices middle / data | field error middle | field error data | data / middle − 1 | ref (data's count) | SSIM middle / data |"
    print "|---:|---|---:|---:|---:|---:|---|"
    for (r = 1; r <= n_heat; r++) {
      km = k(heat, "middle", HR[r]); kd = k(heat, "data", HR[r]); kr = k(heat, "ref_data", HR[r])
      if (!(km in F)) continue
      printf "| %s | %d / %d | %.3e | %.3e | %s | %s | %.3f / %.3f |\n", HR[r], V[km], V[kd], F[km], F[kd], \
        (F[km] > 0 ? pct((F[kd] - F[km]) / F[km]) : "–"), num(F[kr], "%.3e"), S[km], S[kd]
    }
  }

  # --- lossless sizes
  print "\n| mesh | lossless bytes middle | lossless bytes data | data / middle |"
  print "|---|---:|---:|---:|"
  for (i = 1; i <= n_mesh + (heat != ""); i++) {
    m = i <= n_mesh ? M[i] : heat
    bm = BYTES[k(m, "middle", "full")]; bd = BYTES[k(m, "data", "full")]
    if (bm == "" || bd == "") continue
    printf "| %s | %d | %d | %.3f |\n", m, bm, bd, bd / bm
  }
}
