// Hair scattering of Chiang, Bitterli, Tappan and Burley 2016 ("A Practical
// and Controllable Hair and Fur Model for Production Path Tracing"), laid
// out as in pbrt-v3 (Pharr, "The Implementation of a Hair Scattering
// Model"), with the cuticle tilt fix of 2019.
//
// Fibre frame: +x along the tangent, theta from the y-z plane
// (sin theta = w.x), phi about x from +y, z the shading normal. The value
// f is pbrt-v3's: an integrator multiplies it by |wi.z|; that product
// ("projected") is the sum over lobes of Mp * Ap * Np.

// Lobes p = 0 .. pMax - 1 are explicit (R, TT, TRT, TRRT), the residual
// sums the rest (p >= pMax) with an isotropic Np. pMax = 3 as in pbrt-v3
// by default; 1 to 4 trades accuracy for speed (issue 6's knob).
const int HAIR_DEFAULT_EXPLICIT_LOBES = 3;
const int HAIR_MAX_EXPLICIT_LOBES = 4;
const int HAIR_MAX_LOBES = HAIR_MAX_EXPLICIT_LOBES + 1;

const Real3 LUMINANCE_WEIGHTS = Real3(0.212671, 0.715160, 0.072169);

// What a hit point knows about the fibre.
struct HairParams {
    Real h;           // offset across the fibre, [-1, 1]
    Real eta;         // index of refraction of the cortex
    Real betaM;       // longitudinal roughness, [0.01, 1]
    Real betaN;       // azimuthal roughness, [0.01, 1]
    Real betaR;       // longitudinal roughness of lobe R alone (Cycles' coat); betaM in pbrt-v3
    Real alpha;       // cuticle tilt in radians
    Real3 sigmaA;     // absorption per unit fibre radius
    int explicitLobes;// pMax, [1, HAIR_MAX_EXPLICIT_LOBES]
};

// HairParams turned into the quantities the lobes use.
struct HairBsdf {
    Real h;
    Real eta;
    Real3 sigmaA;
    int residual;                // index of the residual lobe = pMax
    Real gammaO;                 // asin(h)
    Real v[HAIR_MAX_LOBES];      // variance of each lobe's Mp
    Real s;                      // logistic scale of Np
    Real sin2kAlpha[3];          // sin(2^k alpha), k = 0, 1, 2
    Real cos2kAlpha[3];
};

// Everything about wo the lobes share.
struct HairOutgoing {
    SinCos thetaO;
    Real phiO;
    Real gammaT;                 // refracted offset angle inside the cortex
    Real3 ap[HAIR_MAX_LOBES];    // attenuation of each lobe, 0 past the residual
    Real lobePdf[HAIR_MAX_LOBES];// lobe choice, proportional to luminance of ap
};

// ---------------------------------------------------------------------------
// Roughness and absorption parametrizations

// d'Eon's longitudinal variance v from beta_m (pbrt-v3's fit).
SHARED_FN Real longitudinalVariance(Real betaM) {
    return sqr(Real(0.726) * betaM + Real(0.812) * sqr(betaM) + Real(3.7) * pow(betaM, Real(20)));
}

// Logistic scale s from beta_n (pbrt-v3's fit, with sqrt(pi / 8)).
SHARED_FN Real azimuthalScale(Real betaN) {
    return Real(0.6266570686577501) *
           (Real(0.265) * betaN + Real(1.194) * sqr(betaN) + Real(5.372) * pow(betaN, Real(22)));
}

// Eumelanin and pheomelanin concentrations to sigma_a (Chiang et al. 2016, eq. 9).
SHARED_FN Real3 sigmaAFromMelanin(Real eumelanin, Real pheomelanin) {
    return eumelanin * Real3(0.419, 0.697, 1.37) + pheomelanin * Real3(0.187, 0.4, 1.05);
}

// A desired diffuse colour in (0, 1] to sigma_a: the inversion of the
// multiple-scattering albedo fitted by Chiang et al. 2016 (eq. 4).
SHARED_FN Real3 sigmaAFromReflectance(Real3 color, Real betaN) {
    Real b = betaN;
    Real denominator = Real(5.969) - Real(0.215) * b + Real(2.532) * b * b - Real(10.73) * b * b * b +
                       Real(5.574) * b * b * b * b + Real(0.245) * b * b * b * b * b;
    Real3 root = log(color) / denominator;
    return root * root;
}

// ---------------------------------------------------------------------------
// Longitudinal scattering Mp (d'Eon et al. 2011)

// log(exp(-x) I0(x)) for x >= 0. The power series converges fast below 20;
// above, the asymptotic series exp(x) / sqrt(2 pi x) * sum_k c_k / x^k is
// accurate to better than 1e-16 before its terms start to grow.
SHARED_FN Real logScaledBesselI0(Real x) {
    if (x < Real(20)) {
        Real quarterX2 = Real(0.25) * x * x;
        Real term = Real(1);
        Real sum = Real(1);
        for (int k = 1; k < 80; ++k) {
            term *= quarterX2 / Real(k * k);
            sum += term;
            if (term < sum * REAL_EPSILON) break;
        }
        return log(sum) - x;
    }
    Real inv8x = Real(1) / (Real(8) * x);
    Real term = Real(1);
    Real sum = Real(1);
    for (int k = 1; k < 40; ++k) {
        term *= sqr(Real(2 * k - 1)) * inv8x / Real(k);
        sum += term;
        if (term < sum * REAL_EPSILON) break;
    }
    return log(sum) - Real(0.5) * log(TWO_PI * x);
}

// Mp = csch(1/v) / (2v) * exp(-sin_i sin_o / v) * I0(cos_i cos_o / v), the
// von Mises-Fisher lobe integrated over phi, about theta_i = -theta_o.
// Evaluated in log space for every v. Its exponent a - b - 1/v equals
// -|(cos_i, sin_i) - (cos_o, -sin_o)|^2 / (2v): written as that distance it
// has no cancellation at the lobe's peak, however small v is.
// csch(1/v) / (2v) = exp(-1/v) / (v (1 - exp(-2/v))).
// Near the fibre sin_i + sin_o (both ~ +-1) keeps only an absolute error
// of a few u, whose square is far below the smallest 2v (2.7e-5): no need
// to form it from the cosines, which would lose more elsewhere.
SHARED_FN Real longitudinalScattering(SinCos thetaI, SinCos thetaO, Real v) {
    Real a = thetaI.c * thetaO.c / v;
    Real distance2 = sqr(thetaI.c - thetaO.c) + sqr(thetaI.s + thetaO.s);
    Real logMp = logScaledBesselI0(a) - distance2 / (Real(2) * v) - log(v) -
                 log(-expm1Accurate(Real(-2) / v));
    return exp(logMp);
}

// theta_o of lobe p as shifted by the cuticle tilt: R by -2 alpha, TT by
// +alpha, TRT by +4 alpha; TRRT and the residual are not shifted (as
// pbrt-v3's residual, from which an explicit TRRT is carved).
SHARED_FN SinCos tiltedThetaO(HairBsdf b, int p, SinCos thetaO) {
    if (p == b.residual) return thetaO;
    SinCos t = thetaO;
    if (p == 0) {
        t.s = thetaO.s * b.cos2kAlpha[1] - thetaO.c * b.sin2kAlpha[1];
        t.c = thetaO.c * b.cos2kAlpha[1] + thetaO.s * b.sin2kAlpha[1];
    } else if (p == 1) {
        t.s = thetaO.s * b.cos2kAlpha[0] + thetaO.c * b.sin2kAlpha[0];
        t.c = thetaO.c * b.cos2kAlpha[0] - thetaO.s * b.sin2kAlpha[0];
    } else if (p == 2) {
        t.s = thetaO.s * b.cos2kAlpha[2] + thetaO.c * b.sin2kAlpha[2];
        t.c = thetaO.c * b.cos2kAlpha[2] - thetaO.s * b.sin2kAlpha[2];
    }
    t.c = abs(t.c);
    return t;
}

// ---------------------------------------------------------------------------
// Azimuthal scattering Np: a logistic trimmed to [-pi, pi]

SHARED_FN Real logistic(Real x, Real s) {
    Real e = exp(-abs(x) / s);
    return e / (s * sqr(Real(1) + e));
}

// Written so exp never overflows.
SHARED_FN Real logisticCdf(Real x, Real s) {
    Real e = exp(-abs(x) / s);
    return x >= Real(0) ? Real(1) / (Real(1) + e) : e / (Real(1) + e);
}

// CDF(pi) - CDF(-pi) = tanh(pi / 2s), without cancellation for large s.
SHARED_FN Real trimmedLogisticMass(Real s) {
    Real e = exp(-PI / s);
    return -expm1Accurate(-PI / s) / (Real(1) + e);
}

SHARED_FN Real trimmedLogistic(Real x, Real s) {
    return logistic(x, s) / trimmedLogisticMass(s);
}

// Inverse CDF of the trimmed logistic; the logit is formed from y and
// 1 - y separately so neither end of (0, 1) loses precision.
SHARED_FN Real sampleTrimmedLogistic(Real u, Real s) {
    Real mass = trimmedLogisticMass(s);
    Real below = logisticCdf(-PI, s);
    Real y = u * mass + below;
    Real oneMinusY = (Real(1) - u) * mass + below;
    return clamp(s * (log(y) - log(oneMinusY)), -PI, PI);
}

// Phi(p): the azimuth, relative to phi_o, into which lobe p scatters.
SHARED_FN Real azimuthalShift(int p, Real gammaO, Real gammaT) {
    return Real(2 * p) * gammaT - Real(2) * gammaO + Real(p) * PI;
}

SHARED_FN Real azimuthalScattering(Real phi, int p, Real s, Real gammaO, Real gammaT) {
    return trimmedLogistic(wrapAngle(phi - azimuthalShift(p, gammaO, gammaT)), s);
}

// ---------------------------------------------------------------------------
// Attenuation Ap

// Unpolarised Fresnel reflectance of a dielectric entered from outside
// (eta = inside / outside > 1, so there is no total internal reflection).
// Written for eta near 1, where the textbook form cancels: the amplitudes'
// numerators eta c - cos_t and c - eta cos_t, multiplied by their
// conjugates, become (eta^2 - 1)(c^2 - sin^2 / eta^2) and 1 - eta^2, and
// cos_t = sqrt(1 - sin^2 / eta^2) = sqrt(eta^2 - 1 + c^2) / eta.
SHARED_FN Real fresnelDielectric(Real cosThetaI, Real eta) {
    Real c = cosThetaI;
    Real sin2ThetaI = (Real(1) - c) * (Real(1) + c);
    Real eta2MinusOne = (eta - Real(1)) * (eta + Real(1));
    Real cosThetaT = sqrt(eta2MinusOne + sqr(c)) / eta;
    Real parallel = eta2MinusOne * (sqr(c) - sin2ThetaI / sqr(eta)) / sqr(eta * c + cosThetaT);
    Real perpendicular = -eta2MinusOne / sqr(c + eta * cosThetaT);
    // Both amplitudes reach -1 at grazing; rounding must not carry F above 1.
    return min(Real(0.5) * (sqr(parallel) + sqr(perpendicular)), Real(1));
}

// 1 - F for the same interface, not by subtraction: near grazing (h -> +-1,
// or theta_o -> +-pi/2) F -> 1 and 1 - F in float keeps only F's rounding,
// u-sized where the exact value is 0 (at c = 0) or far smaller. Each
// polarisation transmits 1 - r^2 = 4 eta c cos_t / (c + eta cos_t)^2
// (resp. (eta c + cos_t)^2), which is relatively exact down to c = 0.
SHARED_FN Real fresnelDielectricTransmittance(Real cosThetaI, Real eta) {
    Real c = cosThetaI;
    Real cosThetaT = sqrt((eta - Real(1)) * (eta + Real(1)) + sqr(c)) / eta;
    Real twoEtaCCosT = Real(2) * eta * c * cosThetaT;
    return min(twoEtaCCosT / sqr(c + eta * cosThetaT) + twoEtaCCosT / sqr(eta * c + cosThetaT), Real(1));
}

// eta^2 - sin^2 theta as eta^2 - 1 + cos^2 theta: with cos theta from the
// direction's other components (fibreTheta) it keeps its precision along
// the fibre, where sin^2 theta -> 1 and eta may be near 1.
SHARED_FN Real etaSquaredMinusSinSquared(Real eta, SinCos theta) {
    return (eta - Real(1)) * (eta + Real(1)) + sqr(theta.c);
}

// sin(gamma_t) = h / eta' with eta' = sqrt(eta^2 - sin^2 theta_o) / cos theta_o,
// multiplied out so theta_o = +-pi/2 (cos theta_o = 0) needs no division by 0.
SHARED_FN Real refractedOffsetAngle(Real h, Real eta, SinCos thetaO) {
    return safeAsin(h * thetaO.c / sqrt(etaSquaredMinusSinSquared(eta, thetaO)));
}

struct HairAttenuation {
    Real3 ap[HAIR_MAX_LOBES];  // 0 past the residual
};

// A0 = F, A1 = (1-F)^2 T, Ap = A(p-1) T F for the explicit lobes p < pMax,
// and the residual sum over p >= pMax, (1-F)^2 F^(pMax-1) T^pMax / (1 - T F),
// written as (1-F) F^(pMax-1) T^pMax (1-F) / ((1-T) + T(1-F)): at h = +-1
// with sigma_a = 0, F = T = 1 and both 1 - F and 1 - T F vanish; this form
// goes to its limit 0 instead of 0/0.
SHARED_FN HairAttenuation hairAttenuation(Real h, Real eta, Real3 sigmaA, SinCos thetaO, Real gammaT,
                                          int explicitLobes) {
    Real cosGammaO = safeSqrt((Real(1) - h) * (Real(1) + h));
    Real cosFresnel = thetaO.c * cosGammaO;
    Real f = RENDER_FAULT == RENDER_FAULT_NO_FRESNEL ? Real(0) : fresnelDielectric(cosFresnel, eta);
    Real oneMinusF = RENDER_FAULT == RENDER_FAULT_NO_FRESNEL ? Real(1) : fresnelDielectricTransmittance(cosFresnel, eta);
    // cos theta_t = sqrt(1 - sin^2 theta_o / eta^2), from cos theta_o.
    Real cosThetaT = sqrt(etaSquaredMinusSinSquared(eta, thetaO)) / eta;
    Real3 opticalDepth = sigmaA * (Real(2) * cos(gammaT) / cosThetaT);
    Real3 t = exp(-opticalDepth);
    Real3 oneMinusT = Real3(-expm1Accurate(-opticalDepth.x), -expm1Accurate(-opticalDepth.y),
                            -expm1Accurate(-opticalDepth.z));

    HairAttenuation a;
    // chain = (1-F) F^(p-1) T^p for lobe p >= 1: A_p = (1-F) chain.
    Real3 chain = oneMinusF * t;
    a.ap[0] = Real3(f);
    for (int p = 1; p < HAIR_MAX_LOBES; ++p) {
        a.ap[p] = Real3(Real(0));
        if (p < explicitLobes) {
            a.ap[p] = oneMinusF * chain;
            chain *= t * f;
        }
    }
    Real3 escape = oneMinusT + t * oneMinusF;
    Real3 ratio = oneMinusF / max(escape, Real3(Real(1e-30)));  // <= 1 / T; 0 when F = T = 1
    a.ap[explicitLobes] = chain * ratio;
    return a;
}

// ---------------------------------------------------------------------------
// The BSDF

SHARED_FN HairBsdf hairBsdfCreate(HairParams params) {
    HairBsdf b;
    b.h = params.h;
    b.eta = params.eta;
    b.sigmaA = params.sigmaA;
    b.residual = clamp(params.explicitLobes, 1, HAIR_MAX_EXPLICIT_LOBES);
    b.gammaO = safeAsin(params.h);
    Real v = longitudinalVariance(params.betaM);
    b.v[0] = longitudinalVariance(params.betaR);
    b.v[1] = Real(0.25) * v;
    for (int p = 2; p < HAIR_MAX_LOBES; ++p) b.v[p] = Real(4) * v;
    b.s = azimuthalScale(params.betaN);
    b.sin2kAlpha[0] = sin(params.alpha);
    b.cos2kAlpha[0] = cos(params.alpha);
    for (int k = 1; k < 3; ++k) {
        b.sin2kAlpha[k] = Real(2) * b.cos2kAlpha[k - 1] * b.sin2kAlpha[k - 1];
        b.cos2kAlpha[k] = sqr(b.cos2kAlpha[k - 1]) - sqr(b.sin2kAlpha[k - 1]);
    }
    return b;
}

// theta of a direction in the fibre frame. cos theta comes from the y-z
// components, not from sqrt(1 - sin^2), so it keeps its precision at grazing.
SHARED_FN SinCos fibreTheta(Real3 w) {
    Real radial = sqrt(sqr(w.y) + sqr(w.z));
    Real len = sqrt(sqr(w.x) + sqr(radial));
    SinCos t;
    t.s = w.x / len;
    t.c = radial / len;
    return t;
}

SHARED_FN HairOutgoing hairOutgoing(HairBsdf b, Real3 wo) {
    HairOutgoing o;
    o.thetaO = fibreTheta(wo);
    o.phiO = safeAtan2(wo.z, wo.y);
    o.gammaT = refractedOffsetAngle(b.h, b.eta, o.thetaO);
    HairAttenuation a = hairAttenuation(b.h, b.eta, b.sigmaA, o.thetaO, o.gammaT, b.residual);
    Real total = Real(0);
    for (int p = 0; p < HAIR_MAX_LOBES; ++p) {
        o.ap[p] = a.ap[p];
        o.lobePdf[p] = dot(a.ap[p], LUMINANCE_WEIGHTS);
        total += o.lobePdf[p];
    }
    for (int p = 0; p < HAIR_MAX_LOBES; ++p) {
        o.lobePdf[p] = total > Real(0) ? o.lobePdf[p] / total : Real(0);
    }
    return o;
}

struct HairScatter {
    Real3 projected;  // f * |wi.z|
    Real pdf;         // of hairBsdfSample, per solid angle
};

SHARED_FN HairScatter hairScatter(HairBsdf b, HairOutgoing o, Real3 wi) {
    SinCos thetaI = fibreTheta(wi);
    Real phi = safeAtan2(wi.z, wi.y) - o.phiO;
    HairScatter r;
    r.projected = Real3(0);
    r.pdf = Real(0);
    for (int p = 0; p <= b.residual; ++p) {
        if (RENDER_FAULT == RENDER_FAULT_DROP_TRT && p == 2) continue;
        Real mp = longitudinalScattering(thetaI, tiltedThetaO(b, p, o.thetaO), b.v[p]);
        Real np = p == b.residual ? INV_TWO_PI : azimuthalScattering(phi, p, b.s, b.gammaO, o.gammaT);
        r.projected += (mp * np) * o.ap[p];
        r.pdf += o.lobePdf[p] * mp * np;
    }
    return r;
}

// f stays finite at the horizon, where it is undefined.
SHARED_FN Real3 bsdfFromProjected(Real3 projected, Real3 wi) {
    return projected / max(abs(wi.z), Real(1e-20));
}

struct HairEvaluation {
    Real3 f;
    Real pdf;
};

SHARED_FN HairEvaluation hairBsdfEvaluate(HairBsdf b, Real3 wo, Real3 wi) {
    HairScatter s = hairScatter(b, hairOutgoing(b, wo), wi);
    HairEvaluation e;
    e.f = bsdfFromProjected(s.projected, wi);
    e.pdf = s.pdf;
    return e;
}

// The estimator's weight f |wi.z| / pdf for an evaluated direction (what
// hairBsdfSample returns as weight for a sampled one); 0 where pdf is 0.
SHARED_FN Real3 hairEvaluationWeight(HairEvaluation e, Real3 wi) {
    return e.pdf > Real(0) ? e.f * abs(wi.z) / e.pdf : Real3(Real(0));
}

struct HairSample {
    Real3 wi;
    Real3 f;
    Real pdf;
    Real3 weight;  // f |wi.z| / pdf
    int lobe;
};

// Samples wi for wo from four uniform numbers: u.x picks the lobe by the
// luminance of Ap, u.y and u.z sample Mp (d'Eon et al. 2013 in the stable
// form of Jakob 2012), u.w samples Np by inverting the trimmed logistic CDF
// (uniform for the residual). pdf is the mixture over all lobes.
SHARED_FN HairSample hairBsdfSample(HairBsdf b, Real3 wo, Real4 u) {
    HairOutgoing o = hairOutgoing(b, wo);

    int p = 0;
    Real pick = u.x;
    while (p < b.residual && pick >= o.lobePdf[p]) {
        pick -= o.lobePdf[p];
        ++p;
    }

    // 1 - cos of the angle to the lobe axis: -v log(u + (1 - u) exp(-2/v)),
    // with u in (0, 1] so the log is finite.
    Real v = b.v[p];
    Real uMp = Real(1) - u.y;
    Real oneMinusCos = clamp(-v * log(uMp + (Real(1) - uMp) * exp(Real(-2) / v)), Real(0), Real(2));
    Real cosAxis = Real(1) - oneMinusCos;
    Real sinAxis = safeSqrt(oneMinusCos * (Real(2) - oneMinusCos));
    Real cosRing = cos(TWO_PI * u.z);
    Real sinRing = sin(TWO_PI * u.z);
    SinCos axis = tiltedThetaO(b, p, o.thetaO);
    // The direction about the axis at theta = -theta_o, then its angle to the y-z plane.
    Real along = -cosAxis * axis.s + sinAxis * cosRing * axis.c;
    Real radial = cosAxis * axis.c + sinAxis * cosRing * axis.s;
    Real aside = sinAxis * sinRing;
    Real sinThetaI = along;
    Real cosThetaI = sqrt(sqr(radial) + sqr(aside));

    Real dphi = p == b.residual ? TWO_PI * u.w
                                   : azimuthalShift(p, b.gammaO, o.gammaT) + sampleTrimmedLogistic(u.w, b.s);
    Real phiI = o.phiO + dphi;

    HairSample s;
    s.wi = Real3(sinThetaI, cosThetaI * cos(phiI), cosThetaI * sin(phiI));
    s.lobe = p;
    HairScatter scatter = hairScatter(b, o, s.wi);
    s.pdf = scatter.pdf;
    s.f = bsdfFromProjected(scatter.projected, s.wi);
    s.weight = scatter.pdf > Real(0) ? scatter.projected / scatter.pdf : Real3(0);
    return s;
}
