//! One evaluation of each model.

#![allow(missing_docs)] // criterion_group! generates an undocumented function.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use terramech::{Preset, SideSlip, Wheel};

fn models(c: &mut Criterion) {
    let wheel = Wheel::paper();
    let soil = Preset::Table1.soil();
    let wong_reece = soil.wong_reece.unwrap();
    let cone_index = soil.cone_index.unwrap();
    let dry_sand = Preset::DrySand.soil().wong_reece.unwrap();
    c.bench_function("wong_reece_resultants_table1", |b| {
        b.iter(|| wong_reece.resultants(&wheel, black_box(0.02), black_box(0.2)))
    });
    // 5 degrees of side slip under Earth's gravity; the lunar regolith
    // adds the bulldozing term.
    let side = SideSlip {
        tan_angle: 5f64.to_radians().tan(),
        gravity: 9.81,
    };
    c.bench_function("wong_reece_lateral_table1", |b| {
        b.iter(|| {
            wong_reece.resultants_with_side_slip(&wheel, black_box(0.02), black_box(0.2), side)
        })
    });
    // What the Rapier plugin evaluates: the same in f32 lanes.
    c.bench_function("wong_reece_lateral_table1_f32", |b| {
        b.iter(|| {
            wong_reece.resultants_with_side_slip_f32(&wheel, black_box(0.02), black_box(0.2), side)
        })
    });
    c.bench_function("wong_reece_lateral_dry_sand", |b| {
        b.iter(|| dry_sand.resultants_with_side_slip(&wheel, black_box(0.02), black_box(0.2), side))
    });
    c.bench_function("wong_reece_lateral_dry_sand_f32", |b| {
        b.iter(|| {
            dry_sand.resultants_with_side_slip_f32(&wheel, black_box(0.02), black_box(0.2), side)
        })
    });
    let lunar = Preset::LunarRegolith.soil().wong_reece.unwrap();
    c.bench_function("wong_reece_lateral_lunar_regolith", |b| {
        b.iter(|| lunar.resultants_with_side_slip(&wheel, black_box(0.02), black_box(0.2), side))
    });
    c.bench_function("wong_reece_resultants_dry_sand", |b| {
        b.iter(|| dry_sand.resultants(&wheel, black_box(0.02), black_box(0.2)))
    });
    c.bench_function("cone_index_evaluate", |b| {
        b.iter(|| cone_index.evaluate(&wheel, black_box(1137.96), black_box(0.2)))
    });
}

criterion_group!(benches, models);
criterion_main!(benches);
