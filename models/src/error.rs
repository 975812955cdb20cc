use thiserror::Error;

/// A model that no plant can simulate, with the element and the problem.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A number that must be finite and positive is not.
    #[error("{element}: {quantity} must be finite and positive, got {value}")]
    NotPositive {
        element: String,
        quantity: &'static str,
        value: f64,
    },
    /// An inertia matrix that is not symmetric positive definite or breaks the triangle
    /// inequality of principal moments.
    #[error("{element}: inertia {problem}")]
    BadInertia { element: String, problem: String },
    /// Anything else, with its explanation.
    #[error("{element}: {problem}")]
    Invalid { element: String, problem: String },
    /// A model file that cannot be read at all (missing, unreadable, not UTF-8).
    #[error("{file}: cannot read the model: {message}")]
    Unreadable { file: String, message: String },
    /// A problem in a model file: the file, the line where it is known (1-based), the
    /// element (e.g. `link "payload"`, `joint "j3"`, `<slung:rotors>`; empty for the
    /// document as a whole) and the problem. Displayed as `FILE:LINE: ELEMENT: PROBLEM`.
    #[error("{}", located(.file, *.line, .element, .problem))]
    InFile {
        file: String,
        line: Option<u32>,
        element: String,
        problem: String,
    },
}

fn located(file: &str, line: Option<u32>, element: &str, problem: &str) -> String {
    let mut s = file.to_string();
    if let Some(l) = line {
        s.push_str(&format!(":{l}"));
    }
    s.push_str(": ");
    if !element.is_empty() {
        s.push_str(element);
        s.push_str(": ");
    }
    s.push_str(problem);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_file_reads_like_a_compiler_message() {
        let e = ModelError::InFile {
            file: "a.urdf".into(),
            line: Some(12),
            element: "link \"payload\"".into(),
            problem: "mass is missing".into(),
        };
        assert_eq!(
            e.to_string(),
            "a.urdf:12: link \"payload\": mass is missing"
        );
        let e = ModelError::InFile {
            file: "a.urdf".into(),
            line: None,
            element: String::new(),
            problem: "no links".into(),
        };
        assert_eq!(e.to_string(), "a.urdf: no links");
    }
}
