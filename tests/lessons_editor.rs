//! The Lessons menu in the editor: each lesson opens on its first figure, with its text, its
//! measure on the heatmap and its layout; the cuts lesson's slider changes the figure.

use uvlab::app::Command;

mod support;

use support::{harness, settle, snapshot};

#[test]
fn every_lesson_opens_on_its_first_figure() {
    let mut harness = harness();
    for name in uvlab::lessons::NAMES {
        harness.state_mut().send(Command::OpenLesson(name));
        harness.run_steps(2);
        settle(&mut harness);
        let app = harness.state();
        let lesson = uvlab::lessons::lesson(name).unwrap();
        let figure = &lesson.figures[0];
        assert!(
            app.document.name.contains(&figure.caption),
            "{name}: {}",
            app.document.name
        );
        assert_eq!(app.look.measure, figure.measure, "{name}");
        let outcome = app.outcome.as_ref().expect("the figure has a layout");
        assert_eq!(outcome.layout.face_chart.len(), figure.mesh.face_count());
        snapshot(&mut harness, &format!("lesson_{name}"));
    }
    // The cuts lesson's figures, through the command its slider sends.
    harness.state_mut().send(Command::OpenLesson("cuts"));
    harness.run_steps(2);
    settle(&mut harness);
    harness.state_mut().send(Command::ShowFigure(4));
    harness.run_steps(2);
    settle(&mut harness);
    let charts = harness.state().outcome.as_ref().unwrap().layout.chart_count;
    assert_eq!(charts, 5, "five cuts, five lunes");
    snapshot(&mut harness, "lesson_cuts_five");
}
