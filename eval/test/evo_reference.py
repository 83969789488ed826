#!/usr/bin/env python3
"""Independent reference values for evo_data_test.cpp, in pure Python (no numpy).

Usage: python3 eval/test/evo_reference.py [DATA_ROOT]   (default ../shared/data)

It differs from the C++ on purpose where it can: the rotation is Horn's closed form
("Closed-form solution of absolute orientation using unit quaternions", JOSA A 1987): the
eigenvector of the largest eigenvalue of the 4x4 matrix N, found by cyclic Jacobi sweeps,
instead of Umeyama's SVD. The scale is sum_i y_i . R x_i / sum_i |x_i|^2 (centred points),
which is the least-squares scale of Umeyama's Eq. 42. Association follows TUM's associate.py
(greedy one-to-one by increasing |dt|) but with evo's test |dt| <= 0.01 s; RPE follows Sturm
et al. IROS 2012 Eq. 1 over every i. Parsing follows the file formats, not the C++ readers.
"""
import bisect
import math
import sys


# ---- files ----

def quat_to_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def read_tum(path):
    out = []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        t, px, py, pz, qx, qy, qz, qw = (float(v) for v in line.split())
        out.append((t, quat_to_matrix(qw, qx, qy, qz), [px, py, pz]))
    return out


def read_euroc(path):
    out = []
    for line in open(path):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        f = line.split(",")
        ns = int(f[0])
        t = float(ns // 10**9) + (ns % 10**9) * 1e-9
        px, py, pz, qw, qx, qy, qz = (float(v) for v in f[1:8])
        out.append((t, quat_to_matrix(qw, qx, qy, qz), [px, py, pz]))
    return out


def read_kitti(path, times_path=None):
    out = []
    for line in open(path):
        if not line.strip():
            continue
        v = [float(x) for x in line.split()]
        out.append((float(len(out)), [v[0:3], v[4:7], v[8:11]], [v[3], v[7], v[11]]))
    if times_path:
        stamps = [float(l) for l in open(times_path) if l.strip()]
        assert len(stamps) == len(out)
        out = [(s, R, p) for s, (_, R, p) in zip(stamps, out)]
    return out


# ---- association (associate.py) ----

def associate(ref, est, max_dt=0.01, offset=0.0):
    order = sorted(range(len(ref)), key=lambda i: ref[i][0])
    stamps = [ref[i][0] for i in order]
    cand = []
    for j, e in enumerate(est):
        t = e[0] + offset
        k = bisect.bisect_left(stamps, t - max_dt)
        while k < len(stamps) and stamps[k] <= t + max_dt:
            i = order[k]
            dt = abs(ref[i][0] - t)
            if dt <= max_dt:
                cand.append((dt, i, j))
            k += 1
    cand.sort()
    used_r, used_e, pairs = set(), set(), []
    for dt, i, j in cand:
        if i in used_r or j in used_e:
            continue
        used_r.add(i)
        used_e.add(j)
        pairs.append((i, j))
    pairs.sort(key=lambda p: (ref[p[0]][0], p[0]))
    return pairs


# ---- Horn alignment ----

def jacobi_max_eigenvector(a):
    n = len(a)
    a = [row[:] for row in a]
    v = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    for _ in range(100):
        off = sum(a[i][j] ** 2 for i in range(n) for j in range(n) if i != j)
        if off < 1e-300:
            break
        for p in range(n):
            for q in range(p + 1, n):
                if a[p][q] == 0.0:
                    continue
                theta = (a[q][q] - a[p][p]) / (2 * a[p][q])
                t = math.copysign(1.0, theta) / (abs(theta) + math.sqrt(theta * theta + 1))
                c = 1 / math.sqrt(t * t + 1)
                s = t * c
                for k in range(n):  # A <- A J
                    akp, akq = a[k][p], a[k][q]
                    a[k][p], a[k][q] = c * akp - s * akq, s * akp + c * akq
                for k in range(n):  # A <- J^T A
                    apk, aqk = a[p][k], a[q][k]
                    a[p][k], a[q][k] = c * apk - s * aqk, s * apk + c * aqk
                for k in range(n):  # V <- V J
                    vkp, vkq = v[k][p], v[k][q]
                    v[k][p], v[k][q] = c * vkp - s * vkq, s * vkp + c * vkq
    best = max(range(n), key=lambda i: a[i][i])
    return [v[k][best] for k in range(n)]


def matvec(R, p):
    return [sum(R[r][c] * p[c] for c in range(3)) for r in range(3)]


def horn(x, y, with_scale):
    """R, t, s minimising sum |y_i - (s R x_i + t)|^2."""
    n = len(x)
    mx = [sum(p[k] for p in x) / n for k in range(3)]
    my = [sum(p[k] for p in y) / n for k in range(3)]
    xc = [[p[k] - mx[k] for k in range(3)] for p in x]
    yc = [[p[k] - my[k] for k in range(3)] for p in y]
    S = [[sum(a[r] * b[c] for a, b in zip(xc, yc)) for c in range(3)] for r in range(3)]
    (sxx, sxy, sxz), (syx, syy, syz), (szx, szy, szz) = S
    N = [[sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
         [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
         [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
         [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz]]
    w, qx, qy, qz = jacobi_max_eigenvector(N)
    R = quat_to_matrix(w, qx, qy, qz)
    s = 1.0
    if with_scale:
        s = sum(sum(a * b for a, b in zip(yi, matvec(R, xi))) for xi, yi in zip(xc, yc)) / \
            sum(sum(a * a for a in xi) for xi in xc)
    Rmx = matvec(R, mx)
    t = [my[k] - s * Rmx[k] for k in range(3)]
    return R, t, s


# ---- metrics ----

def stats(e):
    n = len(e)
    srt = sorted(e)
    mean = sum(e) / n
    med = srt[n // 2] if n % 2 else 0.5 * (srt[n // 2 - 1] + srt[n // 2])
    return {"rmse": math.sqrt(sum(v * v for v in e) / n), "mean": mean, "median": med,
            "std": math.sqrt(sum((v - mean) ** 2 for v in e) / n), "max": srt[-1], "n": n}


def ate(ref, est, mode, **assoc):
    pairs = associate(ref, est, **assoc)
    pr = [ref[i][2] for i, _ in pairs]
    pe = [est[j][2] for _, j in pairs]
    R, t, s = horn(pe, pr, mode == "sim3")
    err = []
    for a, b in zip(pr, pe):
        q = matvec(R, b)
        err.append(math.sqrt(sum((a[k] - (s * q[k] + t[k])) ** 2 for k in range(3))))
    out = stats(err)
    out["scale"] = s
    return out


def inv_mul(A, B):
    """A^-1 B for poses (R, p)."""
    (Ra, pa), (Rb, pb) = A, B
    RaT = [[Ra[c][r] for c in range(3)] for r in range(3)]
    R = [[sum(RaT[r][k] * Rb[k][c] for k in range(3)) for c in range(3)] for r in range(3)]
    return R, matvec(RaT, [pb[k] - pa[k] for k in range(3)])


def rpe(ref, est, delta, **assoc):
    pairs = associate(ref, est, **assoc)
    te, re = [], []
    for i in range(len(pairs) - delta):
        (ri, ei), (rj, ej) = pairs[i], pairs[i + delta]
        dq = inv_mul(ref[ri][1:], ref[rj][1:])
        dp = inv_mul(est[ei][1:], est[ej][1:])
        R, p = inv_mul(dq, dp)
        te.append(math.sqrt(sum(v * v for v in p)))
        sin = 0.5 * math.sqrt((R[2][1] - R[1][2]) ** 2 + (R[0][2] - R[2][0]) ** 2 +
                              (R[1][0] - R[0][1]) ** 2)
        cos = 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1)
        re.append(math.degrees(math.atan2(sin, cos)))
    return stats(te), stats(re)


def main():
    root = (sys.argv[1] if len(sys.argv) > 1 else "../shared/data") + "/trajectories/"
    evo = root + "evo_test_data/"
    fr2_gt, fr2_orb = read_tum(evo + "fr2_desk_groundtruth.txt"), read_tum(evo + "fr2_desk_ORB.txt")
    fr1_gt = read_tum(evo + "freiburg1_xyz-groundtruth.txt")
    fr1_rgbd = read_tum(evo + "freiburg1_xyz-rgbdslam.txt")
    fr1_mono = read_tum(evo + "freiburg1_xyz-ORB_kf_mono.txt")
    v102_gt, v102 = read_euroc(evo + "V102_groundtruth.csv"), read_tum(evo + "V102.txt")
    times = evo + "KITTI_00_gt_times.txt"
    kitti_gt = read_kitti(root + "kitti_odometry/poses/00.txt", times)
    kitti_orb = read_kitti(evo + "KITTI_00_ORB.txt", times)

    print("fr2_desk ORB  ATE se3 ", ate(fr2_gt, fr2_orb, "se3"))
    print("fr2_desk ORB  ATE sim3", ate(fr2_gt, fr2_orb, "sim3"))
    print("fr1_xyz rgbdslam ATE se3", ate(fr1_gt, fr1_rgbd, "se3"))
    print("fr1_xyz mono  ATE sim3", ate(fr1_gt, fr1_mono, "sim3"))
    print("V102          ATE se3 ", ate(v102_gt, v102, "se3"))
    print("KITTI 00 ORB  ATE se3 ", ate(kitti_gt, kitti_orb, "se3"))
    t, r = rpe(fr1_gt, fr1_rgbd, 1)
    print("fr1_xyz rgbdslam RPE d=1 trans", t, "rot deg", r)
    t, r = rpe(fr2_gt, fr2_orb, 10)
    print("fr2_desk ORB  RPE d=10 trans", t, "rot deg", r)


if __name__ == "__main__":
    main()
