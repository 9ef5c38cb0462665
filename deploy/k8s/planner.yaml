# The planner: the entry point robot controllers call. It reaches the grounder through its
# Service and the simulator replicas through the headless Service's DNS name.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: symbolizer-planner
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-planner, app.kubernetes.io/part-of: symbolizer}
spec:
  replicas: 2
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-planner}
  template:
    metadata:
      labels: {app.kubernetes.io/name: symbolizer-planner, app.kubernetes.io/part-of: symbolizer}
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "9091"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 60
      # Replicas on different nodes (and zones) where the cluster has room for it.
      topologySpreadConstraints:
        - maxSkew: 1
          topologyKey: kubernetes.io/hostname
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-planner}
        - maxSkew: 1
          topologyKey: topology.kubernetes.io/zone
          whenUnsatisfiable: ScheduleAnyway
          labelSelector:
            matchLabels: {app.kubernetes.io/name: symbolizer-planner}
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile: {type: RuntimeDefault}
      containers:
        - name: planner
          image: symbolizer:latest
          imagePullPolicy: IfNotPresent
          command: ["symbolizer-planner"]
          args: ["--listen", "0.0.0.0:50051",
                 "--grounder", "symbolizer-grounder:50053",
                 "--sim", "dns:///symbolizer-sim:50052",
                 "--max_concurrent_plans", "4", "--max_queued_plans", "16",
                 "--metrics_listen", "0.0.0.0:9091",
                 "--shutdown_grace_seconds", "45"]
          ports:
            - {name: grpc, containerPort: 50051, protocol: TCP}
            - {name: metrics, containerPort: 9091, protocol: TCP}
          readinessProbe:
            grpc: {port: 50051, service: symbolizer.v1.PlannerService}
            initialDelaySeconds: 2
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50051}
            initialDelaySeconds: 10
            periodSeconds: 10
            failureThreshold: 3
          resources:
            requests: {cpu: 500m, memory: 256Mi}
            limits: {cpu: "2", memory: 1Gi}
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: {drop: ["ALL"]}
          volumeMounts:
            - {name: tmp, mountPath: /tmp}
      volumes:
        - {name: tmp, emptyDir: {}}
---
apiVersion: v1
kind: Service
metadata:
  name: symbolizer-planner
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-planner, app.kubernetes.io/part-of: symbolizer}
spec:
  selector: {app.kubernetes.io/name: symbolizer-planner}
  ports:
    - {name: grpc, port: 50051, targetPort: grpc, protocol: TCP, appProtocol: grpc}
---
# Voluntary disruptions (node drains, upgrades) take down one replica at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: symbolizer-planner
  namespace: symbolizer
  labels: {app.kubernetes.io/name: symbolizer-planner, app.kubernetes.io/part-of: symbolizer}
spec:
  maxUnavailable: 1
  selector:
    matchLabels: {app.kubernetes.io/name: symbolizer-planner}
