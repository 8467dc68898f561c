# A sharded `uam sweep` on Kubernetes: an Indexed Job runs one shard per completion index
# (JOB_COMPLETION_INDEX is K of --shard K/N), each a resumable sweep into its own folder of a
# shared volume; a second Job merges the shards once the first has completed. Kubernetes has
# no dependencies between Jobs, so apply them in two steps (the label picks the object):
#
#   kubectl apply -f deploy/k8s_sweep.yaml -l uam-step=sweep
#   kubectl wait --for=condition=complete --timeout=24h job/uam-sweep
#   kubectl apply -f deploy/k8s_sweep.yaml -l uam-step=merge
#   kubectl wait --for=condition=complete --timeout=1h job/uam-sweep-merge
#
# The image must hold the `uam` binary on PATH and the repository's scenes/ and robot/ in its
# working directory (/uam here); results go to the PersistentVolumeClaim `uam-results`
# (ReadWriteMany, as every shard writes to it). Keep SHARDS, `completions` and
# `parallelism` equal; a pod that fails is retried and resumes its shard (finished runs are
# skipped).
apiVersion: batch/v1
kind: Job
metadata:
  name: uam-sweep
  labels:
    app: uam
    uam-step: sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 3
  maxFailedIndexes: 0
  template:
    metadata:
      labels:
        app: uam
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          image: uam:latest
          workingDir: /uam
          env:
            - name: SHARDS
              value: "4"
          command: ["sh", "-c"]
          args:
            - >-
              exec uam sweep scenes/paper.toml --seeds 0..1000 --controller both
              --out /results/paper/shard-$JOB_COMPLETION_INDEX
              --shard $JOB_COMPLETION_INDEX/$SHARDS --jobs 2
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              memory: 2Gi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: uam-results
---
apiVersion: batch/v1
kind: Job
metadata:
  name: uam-sweep-merge
  labels:
    app: uam
    uam-step: merge
spec:
  backoffLimit: 2
  template:
    metadata:
      labels:
        app: uam
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: uam:latest
          workingDir: /uam
          command: ["sh", "-c"]
          args:
            - >-
              exec uam sweep-merge --out /results/paper/merged
              /results/paper/shard-0 /results/paper/shard-1
              /results/paper/shard-2 /results/paper/shard-3
          resources:
            requests:
              cpu: "1"
              memory: 512Mi
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: uam-results
