// The error estimate's independent replicates (docs/physics.md 12). The samples of a pixel are
// dealt to kReplicates interleaved replicates, sample s to replicate s mod R as its sample
// s div R, and each replicate is the sampler's Owen-scrambled sequence under keys of its own
// (core/sampler.h, ReplicatedSampler). The replicates' means are then independent and identically
// distributed estimates of the pixel, so their spread is an unbiased estimate of the variance of
// the pixel's mean — which the spread of single samples is not: within one scrambled sequence
// the samples are stratified, and σ²/n overstates the error by 1.2–3.2× on the shipped scenes.
#pragma once

namespace terrell {

inline constexpr int kReplicates = 4;

inline int replicateOf(int sampleIndex) { return sampleIndex % kReplicates; }
inline int indexInReplicate(int sampleIndex) { return sampleIndex / kReplicates; }

// How many of the sample indices [first, first + count) belong to `replicate`.
inline unsigned replicateCount(int replicate, int first, int count) {
    auto below = [replicate](int end) {  // indices in [0, end) of the replicate
        return end <= replicate ? 0 : (end - replicate + kReplicates - 1) / kReplicates;
    };
    return unsigned(below(first + count) - below(first));
}

}  // namespace terrell
