kind: job
name: "a\ud83eb"
